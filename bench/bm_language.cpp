// Behaviour language: checking and flattening the shipped library (claim: <= 50 ms), against
// reading the same XML files with the project's reader alone (the floor: file I/O + expat).
// Also loading the flattened table, which is what a control PC does at start-up.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/table_io.hpp>
#include <archangel/config/xml.hpp>

#include "support/compare.hpp"

namespace {

using namespace archangel;

const std::string kLibrary = ARCHANGEL_SOURCE_DIR "/behaviours/library";

std::vector<std::string> library_files() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(kLibrary)) {
    if (e.path().extension() == ".xml") files.push_back(e.path().string());
  }
  return files;
}

void BM_CheckAndFlatten_Library(benchmark::State& state) {
  const std::vector<std::string> paths{kLibrary};
  std::size_t behaviours = 0;
  for (auto _ : state) {
    config::Diagnostics diags;
    const auto set = behaviours::load_behaviour_set(paths, diags);
    const auto table = behaviours::compile(set, diags);
    if (!table) state.SkipWithError("library does not compile");
    behaviours = table ? table->behaviours.size() : 0;
    benchmark::DoNotOptimize(table);
  }
  state.counters["behaviours"] = static_cast<double>(behaviours);
}
BENCHMARK(BM_CheckAndFlatten_Library)->Unit(benchmark::kMicrosecond);

void BM_ReadXmlOnly_Library(benchmark::State& state) {
  const auto files = library_files();
  for (auto _ : state) {
    config::Diagnostics diags;
    for (const auto& f : files) benchmark::DoNotOptimize(config::read_xml_file(f, diags));
  }
  state.counters["files"] = static_cast<double>(files.size());
}
BENCHMARK(BM_ReadXmlOnly_Library)->Unit(benchmark::kMicrosecond);

void BM_LoadTable_Library(benchmark::State& state) {
  config::Diagnostics diags;
  const std::vector<std::string> paths{kLibrary};
  const auto bytes = behaviours::serialize(*behaviours::compile(behaviours::load_behaviour_set(paths, diags), diags));
  for (auto _ : state) {
    std::string why;
    benchmark::DoNotOptimize(behaviours::deserialize(bytes, why));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_LoadTable_Library)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  return archangel::bench::run_and_compare(
      argc, argv, {{"BM_CheckAndFlatten_Library", "BM_ReadXmlOnly_Library", 0}},
      {{"BM_CheckAndFlatten_Library", 50e6}});
}
