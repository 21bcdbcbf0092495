// The EGL choices a command takes from its environment, for machines (and tests) where the default
// does not work:
//   TUDP_EGL_PLATFORMS  comma-separated platforms to try in order: device, surfaceless; "none" tries
//                       nothing (to see the failure message); unset = device,surfaceless
//   TUDP_EGL_LIBRARY    the EGL library to load; unset = libEGL.so.1
// `render` and `bench render` honour them.
#pragma once

#include <string>

#include "sim/egl_context.h"

namespace tudp::tools {

// Throws InputError naming the variable and the expected values for an unknown platform.
sim::EglOptions egl_options_from_env();
// "TUDP_EGL_PLATFORMS=..., TUDP_EGL_LIBRARY=..." for those that are set ("" when neither is), to
// append to an EGL error so that a user sees the environment chose the platforms.
std::string egl_env_note();

}  // namespace tudp::tools
