#pragma once
// Errors of the GL front end. Everything in render/ throws GlError; only app/ prints.

#include <stdexcept>
#include <string>

namespace glint::render {

class GlError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Throws GlError naming `what` if glGetError() reports an error (and drains the queue).
void check_gl(const char* what);

}  // namespace glint::render
