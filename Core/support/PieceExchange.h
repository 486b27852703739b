#pragma once
/// \file PieceExchange.h
/// How a sampling distributed over pieces (the MPI processes of ParaView)
/// talks to the other pieces, without the core knowing MPI or VTK: the
/// filters implement it with their vtkMultiProcessController, the core's
/// tests with threads. The surface sampler uses it to hand the samples it
/// placed near another piece's slab to that piece after each phase (see
/// SurfaceOptions::exchange).

#include "support/Errors.h"

#include <vector>

namespace leaven {

class PieceExchange {
public:
  virtual ~PieceExchange() = default;

  /// Bit of exchange()'s flags: this piece failed (an error or an abort); the
  /// others stop with PieceFailed at the same step.
  static constexpr unsigned kFailed = 1u;

  /// One step of a distributed computation. Every piece calls it the same
  /// number of times, in the same order. \p outgoing[i] goes to piece
  /// \p peers[i] (an empty buffer is still sent); \p incoming[i] receives what
  /// peers[i] sent to this piece in the same step. The peers are listed in
  /// increasing order, never this piece, and the relation is symmetric (a
  /// lists b when b lists a). Returns the bitwise OR of the \p flags of every
  /// piece, peers or not.
  virtual unsigned exchange(const std::vector<int>& peers, const std::vector<std::vector<char>>& outgoing,
                            std::vector<std::vector<char>>& incoming, unsigned flags) = 0;
};

/// Another piece of a distributed computation failed, so this one stopped too.
class PieceFailed : public Error {
public:
  PieceFailed() : Error("another piece (MPI process) of the distributed sampling failed; see its error") {}
};

} // namespace leaven
