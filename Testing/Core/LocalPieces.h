#pragma once
// Pieces of a distributed sampling run as threads of one process: a
// PieceExchange through shared mailboxes and a barrier, as the filters'
// MPI exchange behaves (each step: every piece posts, then every piece reads).
#include "support/PieceExchange.h"

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace leaven::testing {

class LocalPieces {
public:
  explicit LocalPieces(int pieces)
      : pieces_(pieces), mail_(static_cast<std::size_t>(pieces) * static_cast<std::size_t>(pieces)),
        links_(static_cast<std::size_t>(pieces)) {
    for (int p = 0; p < pieces; ++p)
      links_[static_cast<std::size_t>(p)] = Link(this, p);
  }

  PieceExchange* exchange(int piece) { return &links_[static_cast<std::size_t>(piece)]; }
  std::size_t steps(int piece) const { return links_[static_cast<std::size_t>(piece)].steps; }

  /// Runs body(piece) for every piece on its own thread; rethrows the first exception.
  void run(const std::function<void(int)>& body) {
    std::vector<std::thread> threads;
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(pieces_));
    for (int p = 0; p < pieces_; ++p)
      threads.emplace_back([&, p] {
        try {
          body(p);
        } catch (...) {
          errors[static_cast<std::size_t>(p)] = std::current_exception();
        }
      });
    for (std::thread& t : threads)
      t.join();
    for (const std::exception_ptr& e : errors)
      if (e)
        std::rethrow_exception(e);
  }

private:
  struct Link : PieceExchange {
    Link() = default;
    Link(LocalPieces* hub_, int me_) : hub(hub_), me(me_) {}
    unsigned exchange(const std::vector<int>& peers, const std::vector<std::vector<char>>& outgoing,
                      std::vector<std::vector<char>>& incoming, unsigned flags) override {
      return hub->step(me, steps++, peers, outgoing, incoming, flags);
    }
    LocalPieces* hub = nullptr;
    int me = 0;
    std::size_t steps = 0;
  };

  std::vector<char>& box(int from, int to) {
    return mail_[static_cast<std::size_t>(from) * static_cast<std::size_t>(pieces_) + static_cast<std::size_t>(to)];
  }

  unsigned step(int me, std::size_t s, const std::vector<int>& peers, const std::vector<std::vector<char>>& outgoing,
                std::vector<std::vector<char>>& incoming, unsigned flags) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 0; i < peers.size(); ++i)
        box(me, peers[i]) = outgoing[i];
      flags_[s % 2] |= flags;
    }
    barrier();
    unsigned all;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      incoming.assign(peers.size(), {});
      for (std::size_t i = 0; i < peers.size(); ++i)
        incoming[i] = box(peers[i], me);
      all = flags_[s % 2];
      if (me == 0)
        flags_[(s + 1) % 2] = 0; // nobody posts for the next step before the barrier below
    }
    barrier();
    return all;
  }

  void barrier() {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::size_t generation = generation_;
    if (++waiting_ == pieces_) {
      waiting_ = 0;
      ++generation_;
      cv_.notify_all();
    } else {
      cv_.wait(lock, [&] { return generation_ != generation; });
    }
  }

  int pieces_;
  std::vector<std::vector<char>> mail_;
  std::vector<Link> links_;
  unsigned flags_[2] = {0, 0};
  std::mutex mutex_;
  std::condition_variable cv_;
  int waiting_ = 0;
  std::size_t generation_ = 0;
};

} // namespace leaven::testing
