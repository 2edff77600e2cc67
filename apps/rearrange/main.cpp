// rearrange: the command-line tool. Subcommands live in cmd_*.cpp and register themselves.

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <streambuf>
#include <string>

#include "bench_shards.hpp"
#include "command.hpp"
#include "process.hpp"
#include "rearrange/core/error.hpp"

namespace rearrange::cli {

std::vector<std::string>& commandLine() {
  static std::vector<std::string> args;
  return args;
}

std::string dataDir() {
  // Absolute and without a trailing separator: the plot script is found beside it (its parent's
  // scripts/), and a relative or empty path would take it from the working directory. Empty is
  // unset, as for HOME and XDG_CACHE_HOME.
  if (const char* env = std::getenv("REARRANGE_DATA_DIR"); env && *env) {
    std::error_code ec;
    std::filesystem::path dir = std::filesystem::absolute(env, ec).lexically_normal();
    if (ec) return env;
    if (dir.filename().empty()) dir = dir.parent_path();
    return dir.string();
  }
  // An installed binary finds its data beside it: <prefix>/bin/rearrange,
  // <prefix>/share/rearrange/data.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "rearrange" / "data";
    if (std::filesystem::is_directory(installed / "scenes", ec)) return installed.string();
  }
  return REARRANGE_DATA_DIR;
}

namespace {

/// Passes what a stream prints on to `target`, writing control characters other than newline and
/// tab (escape, carriage return, backspace, DEL, ...) as escapes (printable()): nothing a command
/// prints, text of its input files included, can drive the terminal. Where text from input may
/// hold a newline, the commands pass it through printable() themselves.
class PrintableStreambuf : public std::streambuf {
 public:
  explicit PrintableStreambuf(std::streambuf* target) : target_(target) {}
  std::streambuf* target() const { return target_; }

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    const auto byte = static_cast<unsigned char>(c);
    if (byte == '\n' || byte == '\t' || (byte >= 0x20 && byte != 0x7f))
      return target_->sputc(static_cast<char>(c));
    const std::string escaped = printable(std::string(1, static_cast<char>(byte)));
    target_->sputn(escaped.data(), static_cast<std::streamsize>(escaped.size()));
    return c;
  }
  // A piece is passed on in one call (one write to an unbuffered stderr), not byte by byte.
  std::streamsize xsputn(const char* text, std::streamsize count) override {
    const std::string piece(text, static_cast<std::size_t>(count));
    bool plain = true;
    for (unsigned char byte : piece)
      plain = plain && (byte == '\n' || byte == '\t' || (byte >= 0x20 && byte != 0x7f));
    if (plain) return target_->sputn(text, count) == count ? count : 0;
    for (char c : piece) overflow(static_cast<unsigned char>(c));
    return count;
  }
  int sync() override { return target_->pubsync(); }

 private:
  std::streambuf* target_;
};

constexpr const char* kEmptyValue = "the value is empty";

/// Adds to every option and argument of `app`'s subcommands that takes a value a check refusing
/// the empty value, which names no file, folder, link or joint: `solve --out ''` wrote nothing
/// and said nothing, `--cache-dir ''` meant the default, `bench --emit-problems ''` was ignored.
void refuseEmptyValues(CLI::App& app) {
  // No description, so that --help shows each option's type and default as before.
  const CLI::Validator nonEmpty(
      [](std::string& value) { return value.empty() ? std::string(kEmptyValue) : ""; }, "");
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* option : sub->get_options())
      if (option->get_type_size_max() > 0) option->check(nonEmpty);
    refuseEmptyValues(*sub);
  }
}

/// Refuses, before CLI11 parses `args`, an argument `--name=` (an empty value after '='), with the
/// message of refuseEmptyValues(): CLI11 took the next argument as its value, so
/// `solve --out= --precompute` wrote the plan to `./--precompute` and lost the flag. Arguments
/// after `--` are positional and left alone.
void refuseEmptyValuesAfterEquals(const std::vector<std::string>& args) {
  for (std::size_t i = 1; i < args.size() && args[i] != "--"; ++i) {
    const std::string& arg = args[i];
    if (arg.size() > 3 && arg.compare(0, 2, "--") == 0 && arg.back() == '=' &&
        arg.find('=') == arg.size() - 1)
      throw CLI::ValidationError(arg.substr(0, arg.size() - 1), kEmptyValue);
  }
}

/// The option of `app` or of one of its subcommands given more often than it takes a value, or
/// null: CLI11 said "--runs: At Most 1 required but received 2" for `--runs 1 --runs 2`.
const CLI::Option* optionGivenTooOften(CLI::App& app) {
  for (const CLI::Option* option : app.get_options())
    if (option->get_multi_option_policy() == CLI::MultiOptionPolicy::Throw &&
        option->count() > static_cast<std::size_t>(std::max(1, option->get_items_expected_max())))
      return option;
  for (CLI::App* sub : app.get_subcommands({}))
    if (const CLI::Option* option = optionGivenTooOften(*sub)) return option;
  return nullptr;
}

/// `code`, once standard output is flushed; 2 if it could not be written (a full disk, a closed
/// stdout): the result line was lost and the command exited 0.
int withOutputWritten(int code) {
  errno = 0;
  std::cout.flush();
  const bool failed = !std::cout.good() || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed) return code;
  const int error = errno;
  std::cerr << "error: writing the standard output failed"
            << (error ? std::string(": ") + std::strerror(error) : std::string())
            << "; what the command printed is incomplete\n";
  return 2;
}

}  // namespace

}  // namespace rearrange::cli

int main(int argc, char** argv) {
  // A stop signal from here on ends the process saying so (bench_shards.hpp), not by the default
  // action without a word (bench and bench merge, stopped in their first tens of milliseconds).
  // bench keeps the handler and sets its own words; the other commands get the default actions
  // back once their arguments are read. Only the dynamic linker's few milliseconds before main()
  // remain without it.
  rearrange::cli::stopOnSignals(") before the command's work began: nothing was done\n");
  if (!rearrange::cli::tieToParent()) return 2;
  // A write to a closed pipe fails (EPIPE) instead of ending the process: `bench ... 2>&1 | head`
  // ended bench at its next progress line, before any report was written. The failure is found
  // when the output is flushed (withOutputWritten()).
  std::signal(SIGPIPE, SIG_IGN);
  rearrange::cli::PrintableStreambuf out(std::cout.rdbuf()), err(std::cerr.rdbuf());
  std::cout.rdbuf(&out);
  std::cerr.rdbuf(&err);
  struct Restore {  // the streams outlive main(): give them their buffers back
    std::streambuf *out, *err;
    ~Restore() {
      std::cout.flush();
      std::cout.rdbuf(out);
      std::cerr.rdbuf(err);
    }
  } restore{out.target(), err.target()};
  CLI::App app{
      "rearrange: multi-object rearrangement planning for a robot arm (mRS, fmRS, Bi-RRT, PRM)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", rearrange::cli::versionText());
  // --help shows every option's default.
  app.option_defaults()->always_capture_default();
  rearrange::cli::commandLine().assign(argv, argv + argc);
  std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
  for (const auto& setup : rearrange::cli::CommandRegistry::commands()) {
    const std::size_t before = app.get_subcommands({}).size();
    auto run = setup(app);
    auto subs = app.get_subcommands({});
    if (subs.size() > before) runners.emplace_back(subs.back(), std::move(run));
  }
  rearrange::cli::refuseEmptyValues(app);
  // A first argument that is neither an option nor a subcommand: name it and list them.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::cerr << "error: '" << rearrange::printable(argv[1])
                << "' is not a subcommand; the subcommands are: " << rearrange::joinedNames(names)
                << "\nRun with --help for more information.\n";
      return 2;
    }
  }
  // Messages echo arguments and file contents: printable() keeps their control characters from
  // reaching the terminal (rearrange::Error's what() is printable already).
  try {
    rearrange::cli::refuseEmptyValuesAfterEquals(rearrange::cli::commandLine());
    app.parse(argc, argv);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (const CLI::Option* option = rearrange::cli::optionGivenTooOften(app)) {
      const std::size_t times = option->count();
      std::cerr << "error: " << rearrange::printable(option->get_name()) << " is given "
                << (times == 2 ? std::string("twice") : std::to_string(times) + " times")
                << "; it takes one value: give it once\n";
      return 2;
    }
    std::cerr << rearrange::printable(e.what()) << "\nRun with --help for more information.\n";
    return 2;
  } catch (const rearrange::Error& e) {  // a numeric option (numeric_options.hpp)
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  if (!app.got_subcommand("bench")) rearrange::cli::defaultStopActions();
  int code = 2;
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) {
        code = run();
        break;
      }
  } catch (const rearrange::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << rearrange::printable(e.what()) << "\n";
    code = 4;
  }
  return rearrange::cli::withOutputWritten(code);
}
