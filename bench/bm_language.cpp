// Behaviour language: checking and flattening the shipped library (claim: <= 50 ms), against
// reading the same XML files with the project's reader alone (the floor: file I/O + expat).
// Also loading the flattened table, which is what a control PC does at start-up, the CRC-32 of
// table files and recordings, and how the checker grows with the shape of a set (a chain, a
// lattice of shared children; near misses of long names): each against a smaller one of the same
// shape, or the same set without the misses.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <archangel/behaviours/compile.hpp>
#include <archangel/behaviours/parse.hpp>
#include <archangel/behaviours/table_io.hpp>
#include <archangel/config/xml.hpp>

#include "behaviour_shapes.hpp"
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

// The CRC-32 that checks every record of a recording (a replay reads each twice: the summary
// pass and the replay) and a table file: slicing by 8, against the bit-at-a-time loop recordings
// were read with before (the baseline), over 1 MiB.
std::vector<std::uint8_t> crc_input() {
  std::vector<std::uint8_t> data(1 << 20);
  std::uint32_t x = 1;
  for (auto& b : data) {
    x = x * 1103515245u + 12345u;
    b = static_cast<std::uint8_t>(x >> 16);
  }
  return data;
}

void BM_Crc32(benchmark::State& state) {
  const auto data = crc_input();
  for (auto _ : state) benchmark::DoNotOptimize(behaviours::crc32(data));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_Crc32)->Unit(benchmark::kMicrosecond);

void BM_Crc32_Bitwise(benchmark::State& state) {
  const auto data = crc_input();
  for (auto _ : state) {
    std::uint32_t crc = 0xFFFFFFFFu;
    for (const std::uint8_t b : data) {
      crc ^= b;
      for (int i = 0; i < 8; ++i) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    benchmark::DoNotOptimize(~crc);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * data.size()));
}
BENCHMARK(BM_Crc32_Bitwise)->Unit(benchmark::kMicrosecond);

// ---- the checker's growth: sets shaped to make a careless pass walk every path ----------------

// Parses and compiles (what `archangel check` does) one in-memory set; errors are expected for a
// chain (too deep), the work is all the checker's passes either way.
void check_set(benchmark::State& state, const std::string& xml, std::size_t behaviours) {
  const std::vector<behaviours::SourceText> sources{{"set.xml", xml}};
  for (auto _ : state) {
    config::Diagnostics diags;
    const auto set = behaviours::parse_behaviour_set(sources, diags);
    benchmark::DoNotOptimize(behaviours::compile(set, diags));
  }
  state.counters["behaviours"] = static_cast<double>(behaviours);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * xml.size()));
}

// b0 lists b1, which lists b2, ...: N behaviours, N levels (refused as too deep; every pass runs).
void BM_Check_Chain(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  check_set(state, test::as_document(test::chain_behaviours(n)), static_cast<std::size_t>(n));
}
BENCHMARK(BM_Check_Chain)->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond);

// A root over 15 levels of W behaviours, each listing all W of the next: W^15 paths.
void BM_Check_Lattice(benchmark::State& state) {
  const auto w = static_cast<int>(state.range(0));
  constexpr int kLevels = 15;
  check_set(state, test::as_document(test::lattice_behaviours(w, kLevels)), static_cast<std::size_t>(1 + w * kLevels));
}
BENCHMARK(BM_Check_Lattice)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

// A root listing 4000 behaviours of 120-letter names, every reference a near miss: each error
// shown looks for the name meant among all 4000, within Diagnostics' budget for a run. The
// baseline is the same set with every reference right.
void BM_Check_MisspeltLongNames(benchmark::State& state) {
  check_set(state, test::as_document(test::long_named_behaviours(4000, true)), 4001);
}
BENCHMARK(BM_Check_MisspeltLongNames)->Unit(benchmark::kMillisecond);

void BM_Check_LongNames(benchmark::State& state) {
  check_set(state, test::as_document(test::long_named_behaviours(4000, false)), 4001);
}
BENCHMARK(BM_Check_LongNames)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  return archangel::bench::run_and_compare(
      argc, argv,
      {{"BM_CheckAndFlatten_Library", "BM_ReadXmlOnly_Library", 0},
       {"BM_Crc32", "BM_Crc32_Bitwise", 0.25},
       // 4x the behaviours: linear work is 4x (the passes that recursed or rescanned were 16x).
       {"BM_Check_Chain/4000", "BM_Check_Chain/1000", 5},
       // 2x the width: 4x the behaviour lists' entries; the paths are 2^15 times as many.
       {"BM_Check_Lattice/8", "BM_Check_Lattice/4", 8},
       // 4000 near misses of 120-letter names: the search for the names meant is budgeted (it was
       // 100 shown errors x 4000 names x 121^2 letter pairs, seconds, before).
       {"BM_Check_MisspeltLongNames", "BM_Check_LongNames", 3}},
      {{"BM_CheckAndFlatten_Library", 50e6}});
}
