#pragma once
// The `archangel` subcommands. Each add_* registers one subcommand on the app and sets `run` to
// what executes it; exit codes: 0 success, 1 the input is wrong (diagnostics printed), 2 usage.
#include <functional>

namespace CLI {
class App;
}

namespace archangel::cli {

using Runner = std::function<int()>;

inline constexpr int kExitOk = 0;
inline constexpr int kExitInput = 1;
inline constexpr int kExitUsage = 2;

void add_check(CLI::App& app, Runner& run);
void add_flatten(CLI::App& app, Runner& run);
void add_sim(CLI::App& app, Runner& run);
void add_bench_loop(CLI::App& app, Runner& run);
void add_daemon(CLI::App& app, Runner& run);

// "archangel VERSION (git COMMIT)": the release and the commit it is built from (revision.cpp).
[[nodiscard]] const char* version_line() noexcept;

}  // namespace archangel::cli
