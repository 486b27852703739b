#pragma once
/// \file Errors.h
/// Typed exceptions thrown by the Leaven core. Every core entry point checks
/// its input before any parallel work starts and throws one of these; the VTK
/// filters catch them and turn them into error messages.

#include <stdexcept>
#include <string>

namespace leaven {

/// Base class of every exception the core throws.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The input (mesh, options, file) cannot be processed; what() says why.
class InvalidInput : public Error {
public:
  using Error::Error;
};

/// A computation would need more than a limit allows (memory, particles,
/// candidates); what() says how much, the limit, and which option raises it.
/// Checked before the memory is allocated.
class LimitExceeded : public InvalidInput {
public:
  using InvalidInput::InvalidInput;
};

/// An allocation failed although the budget allowed it (the machine or a
/// memory cap refused); what() says what was being allocated and its size.
class OutOfMemory : public Error {
public:
  using Error::Error;
};

/// The user asked to stop (the progress callback returned false).
class Aborted : public Error {
public:
  Aborted() : Error("aborted by the user") {}
};

} // namespace leaven
