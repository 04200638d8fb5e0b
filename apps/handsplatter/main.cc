// handsplatter: finger joint angles from photos of a hand (see README.md).
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.h"
#include "flags.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/log.h"

namespace {

constexpr int kExitRuntimeFailure = 1;
constexpr int kExitUsage = 2;

void print_error(const std::string& what, const std::string& where) {
  std::fprintf(stderr, "handsplatter: %s%s%s\n", what.c_str(), where.empty() ? "" : ": ",
               where.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f, a cluster job's) a write then fails with EFBIG and the
  // tool says which file, as for a full disk, instead of dying of SIGXFSZ without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "HandSplatter measures finger joint angles (digital goniometry) from 15-30 photos of a "
      "hand taken along a 180 degree arc.",
      "handsplatter"};
  app.set_version_flag("--version", std::string("handsplatter ") + HS_VERSION +
                                        " (built for " HS_TARGET_ISA ")");
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Print more detail about each stage");
  app.add_flag("-q,--quiet", quiet, "Print only warnings and errors")->excludes("--verbose");
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 the work failed (bad input, a tool failed), 2 usage error.\n"
      "Run `handsplatter COMMAND --help` for a command's options.");
  app.parse_complete_callback([&] {
    hs::set_verbosity(quiet     ? hs::Verbosity::kQuiet
                      : verbose ? hs::Verbosity::kVerbose
                                : hs::Verbosity::kNormal);
  });
  hs::cli::register_demo(app);
  hs::cli::register_measure(app);
  hs::cli::register_study(app);  // and study-page
  hs::cli::register_sweep(app);
  hs::cli::register_landmarks(app);
  hs::cli::register_agreement(app);
  hs::cli::register_synth(app);
  hs::cli::register_inspect(app);
  hs::cli::register_splat(app);
  hs::cli::register_model_dump(app);
  hs::cli::register_serve(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::Success&) {
    return 0;  // --list-options printed what was asked
  } catch (const CLI::ParseError& e) {
    print_error(e.what(), "command line (see `handsplatter --help`)");
    return kExitUsage;
  } catch (const hs::OptionError& e) {
    print_error(e.what_part(), hs::cli::flag_of(e.field()).value_or(e.where()));
    return kExitUsage;
  } catch (const hs::UsageError& e) {
    print_error(e.what_part(), e.where());
    return kExitUsage;
  } catch (const hs::Error& e) {
    print_error(e.what_part(), e.where());
    return kExitRuntimeFailure;
  } catch (const std::bad_alloc&) {
    print_error("out of memory", "");
    return kExitRuntimeFailure;
  } catch (const std::exception& e) {
    print_error(std::string("internal error (please report): ") + e.what(), "");
    return kExitRuntimeFailure;
  }
  return 0;
}
