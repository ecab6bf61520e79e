// tests/common/expect_error.hpp — the one helper every test uses to check an error path: the call
// throws the expected exception type and its message contains the expected parts.
#pragma once

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "ctopt/core/error.hpp"

namespace ctopt::test_support {

/// Runs f, expects it to throw E, and checks that the message contains every given substring.
/// A different exception type, or none, is a test failure.
template <class E, class F>
void expect_throw_with(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected an exception whose message contains '" << *parts.begin() << "'";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "message \"" << msg << "\" lacks \"" << p << "\"";
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type, message: " << e.what();
  }
}

/// Same for a single substring.
template <class E, class F>
void expect_throw_with(F&& f, const std::string& part) {
  expect_throw_with<E>(std::forward<F>(f), {part});
}

/// Expects ctopt::InvalidArgument whose message contains `part`.
template <class F>
void expect_invalid(F&& f, const std::string& part) {
  expect_throw_with<InvalidArgument>(std::forward<F>(f), {part});
}

/// Expects ctopt::InvalidArgument whose message contains every one of `parts`.
template <class F>
void expect_invalid(F&& f, std::initializer_list<std::string> parts) {
  expect_throw_with<InvalidArgument>(std::forward<F>(f), parts);
}

}  // namespace ctopt::test_support
