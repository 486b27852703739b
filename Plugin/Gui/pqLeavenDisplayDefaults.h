/**
 * @class   pqLeavenDisplayDefaults
 * @brief   ParaView GUI: shows each Leaven output the way it is meant to be read
 *
 * An auto-start component of the Leaven plugin (Qt, loaded by the paraview
 * GUI only). When a representation of a Leaven filter's output is added to a
 * render view (Apply in the GUI, or Show() in its Python shell), it sets, once
 * the output's data information is there (at once, normally: Show() updates
 * the pipeline first),
 *
 * - for the samplers: shows the particles as spheres (Point Gaussian, shader
 *   Sphere, scaled by the point array Spacing with GaussianRadius 0.5, no
 *   scale function: diameter = the guaranteed minimum distance, so two
 *   particles at that distance touch and none overlap), colours them
 *   (styleFor() says by what and why) and points the camera at them;
 * - for Sampling Quality: the same spheres where the particles have a Spacing
 *   array, coloured by SpacingRatio;
 * - for the Signed Distance Field: colours by SignedDistance with the
 *   diverging preset Cool to Warm on a range symmetric about 0 ([-m, m], m the
 *   largest |value|), so white is the surface, blue inside, red outside, and
 *   keeps that range (the colour map's automatic rescale is set to Never).
 *
 * Representations restored from a state file are left as saved.
 */

#ifndef pqLeavenDisplayDefaults_h
#define pqLeavenDisplayDefaults_h

#include <QObject>

class pqDataRepresentation;
class pqRenderView;
class pqRepresentation;
class pqView;

class pqLeavenDisplayDefaults : public QObject
{
  Q_OBJECT

public:
  /// How a Leaven output is displayed.
  struct Style
  {
    bool Spheres = false;             ///< Point Gaussian spheres scaled by Spacing
    const char* ColorArray = nullptr; ///< point array to colour by; nullptr: solid colour
    int Component = -1;               ///< component of ColorArray; -1: magnitude
    bool SymmetricRange = false;      ///< diverging map on [-m, m]
    bool ResetCamera = false;         ///< reset the camera onto the output
  };

  /// The style of the output of the filter proxy named \p xmlName (group
  /// "filters"); false when it is not a Leaven filter.
  static bool styleFor(const char* xmlName, Style& style);

  pqLeavenDisplayDefaults(QObject* parent = nullptr);
  ~pqLeavenDisplayDefaults() override;

  void startup();
  void shutdown();

private:
  Q_DISABLE_COPY(pqLeavenDisplayDefaults)

  void watchView(pqView* view);
  void onRepresentationAdded(pqRenderView* view, pqRepresentation* representation);
  static void apply(pqRenderView* view, pqDataRepresentation* representation, const Style& style);
};

#endif
