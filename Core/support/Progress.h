#pragma once
/// \file Progress.h
/// Progress reporting and abort for long core computations.
///
/// A Progress wraps a user callback that receives a fraction in [0, 1] and
/// returns false to request an abort. report() is called only from the thread
/// that called the core function (never from worker threads), so a callback
/// may touch GUI or VTK state. When the callback asks to stop, report() throws
/// leaven::Aborted, which unwinds the computation cleanly.

#include "support/Errors.h"

#include <functional>
#include <utility>

namespace leaven {

class Progress {
public:
  /// Returns false to abort.
  using Callback = std::function<bool(double fraction)>;

  Progress() = default;
  explicit Progress(Callback callback) : callback_(std::move(callback)) {}

  /// Reports \p fraction of this (sub-)range as done; throws Aborted on request.
  void report(double fraction) const {
    if (callback_ && !callback_(begin_ + (end_ - begin_) * fraction))
      throw Aborted();
  }

  /// A progress object whose [0, 1] maps onto [from, to] of this one.
  Progress sub(double from, double to) const {
    Progress p(*this);
    p.begin_ = begin_ + (end_ - begin_) * from;
    p.end_ = begin_ + (end_ - begin_) * to;
    return p;
  }

private:
  Callback callback_;
  double begin_ = 0.0;
  double end_ = 1.0;
};

} // namespace leaven
