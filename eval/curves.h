// The training curves of a run folder (`tudp-bench train --out RUN`): the loss and the probed keyframe
// error (training and validation samples) against the step, drawn from RUN/curve.csv as
// RUN/curve_loss.{svg,png} and RUN/curve_error.{svg,png}.
#pragma once

#include <filesystem>

namespace tudp::eval {

// Draws the plots; the error plot only when the curve holds probed figures. InputError naming the file
// when curve.csv is missing or malformed.
void write_training_plots(const std::filesystem::path& run);

}  // namespace tudp::eval
