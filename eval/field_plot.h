// The velocity-field figure (policy/field.h) as SVG and PNG: one panel per field side by side, each a
// heat map of |eps| (red small, blue large, as the paper draws it; the score red where high) with
// arrows showing where an iterate at that point moves, the label action as a blue star and the
// checkpoint's own action as a cross.
#pragma once

#include <filesystem>
#include <string>

#include "policy/field.h"

namespace tudp::eval {

std::string field_svg(const policy::VelocityField& field);
// InputError naming the file when it cannot be written
void write_field_png(const policy::VelocityField& field, const std::filesystem::path& file);
// FILE.svg, FILE.png and FILE.json beside each other (`stem` without extension), each written whole
// or not at all
void write_field_files(const policy::VelocityField& field, const std::filesystem::path& stem);

}  // namespace tudp::eval
