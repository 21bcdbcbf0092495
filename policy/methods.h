// The learned methods and TUDP's two inference steps, as enums with one name each (sim/names.h):
// what configs, checkpoints and command lines spell, parsed once where they are read.
#pragma once

#include <string>

#include "sim/names.h"

namespace tudp::policy {

// TUDP (the time-unified field with action discrimination) or the time-varying diffusion baseline
enum class Method { kTudp, kDdpm };
inline constexpr NameTable<Method, 2> kMethodNames = {{{Method::kTudp, "tudp"}, {Method::kDdpm, "ddpm"}}};
constexpr const NameTable<Method, 2>& names(Method) {
  return kMethodNames;
}
inline const char* to_string(Method m) {
  return name_in(kMethodNames, m);
}
// InputError "method 'x': expected one of tudp, ddpm"
inline Method parse_method(const std::string& name) {
  return parse_name(kMethodNames, name, "method");
}

// How a TUDP inference iteration moves (TudpConfig::step): to the field's point D(x, y) at once, or
// the paper's y - eps(x, y), at most the velocity limit per step
enum class TudpStep { kTarget, kField };
inline constexpr NameTable<TudpStep, 2> kTudpStepNames = {
    {{TudpStep::kTarget, "target"}, {TudpStep::kField, "field"}}};
constexpr const NameTable<TudpStep, 2>& names(TudpStep) {
  return kTudpStepNames;
}
inline const char* to_string(TudpStep s) {
  return name_in(kTudpStepNames, s);
}

}  // namespace tudp::policy
