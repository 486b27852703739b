#pragma once
/// \file Uninitialized.h
/// A vector for large buffers that are written in full right after they are
/// made: vector<T>(n) or resize(n) leaves trivial elements unset instead of
/// zero-filling them on one thread (a serial pass over memory the parallel
/// loops then write again). The pages are first touched by those loops.

#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace leaven {

/// std::allocator, except that value-initialisation is default-initialisation.
template <class T> class DefaultInitAllocator : public std::allocator<T> {
public:
  template <class U> struct rebind { using other = DefaultInitAllocator<U>; };
  DefaultInitAllocator() = default;
  template <class U> DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

  template <class U> void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args> void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T> using BufferVector = std::vector<T, DefaultInitAllocator<T>>;

} // namespace leaven
