// Each subcommand lives in its own cmd_<name>.cc and registers itself here, in the order `--help`
// lists them. A command's callback throws hs::Error (exit 1) or hs::UsageError (exit 2); main()
// turns those into the one-line message `handsplatter: <what>: <where>`.
#pragma once

#include <CLI/CLI.hpp>

namespace hs::cli {

void register_demo(CLI::App& app);
void register_measure(CLI::App& app);
void register_study(CLI::App& app);  // study and study-page
void register_sweep(CLI::App& app);
void register_landmarks(CLI::App& app);
void register_agreement(CLI::App& app);
void register_synth(CLI::App& app);  // synth and synth-cohort
void register_inspect(CLI::App& app);
void register_splat(CLI::App& app);  // splat train, render, eval
void register_model_dump(CLI::App& app);
void register_serve(CLI::App& app);

}  // namespace hs::cli
