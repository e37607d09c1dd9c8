// Fuzz target: what the machine says of itself (rt/process.cpp, read_machine): the kernel's CPU
// lists and masks, /proc/interrupts and the IRQs' affinities, as `run`, `bench-loop` and
// `check --machine` read them. The input is the control CPU (its first byte) and then the files'
// texts, split at NUL bytes; whatever they hold, reading and judging them ends, and every
// shortfall is in the line the start-up summary prints.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <archangel/rt/process.hpp>

namespace {

constexpr const char* kFiles[] = {
    "proc/sys/kernel/osrelease",
    "proc/sys/kernel/version",
    "sys/kernel/realtime",
    "sys/devices/system/cpu/isolated",
    "sys/devices/system/cpu/nohz_full",
    "sys/devices/system/cpu/cpuidle/current_driver",
    "proc/irq/default_smp_affinity",
    "proc/interrupts",
    "sys/devices/system/cpu/cpu1/cpufreq/scaling_governor",
    "sys/devices/system/cpu/cpu1/topology/thread_siblings_list",
    "proc/irq/0/effective_affinity_list",
    "proc/irq/1/smp_affinity_list",
    "proc/irq/24/effective_affinity_list",
    "proc/irq/26/smp_affinity_list",
};

// The machine's files, in the working directory (CTest's: the build's), one tree rewritten for
// every input: libFuzzer ends without running exit handlers, so a tree per process would be left.
const std::filesystem::path& root() {
  static const std::filesystem::path dir = std::filesystem::absolute("fuzz_machine.root");
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int cpu = static_cast<int>(data[0] % 10) - 2;  // -2..7: not pinned, or a CPU
  std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  std::filesystem::remove_all(root());
  for (const char* file : kFiles) {
    const auto cut = rest.find('\0');
    const std::string_view text = rest.substr(0, cut);
    if (!text.empty()) {  // an empty text: the file is not there
      const auto path = root() / file;
      std::filesystem::create_directories(path.parent_path());
      std::ofstream(path, std::ios::binary) << text;
    }
    if (cut == std::string_view::npos) break;
    rest.remove_prefix(cut + 1);
  }
  const archangel::rt::MachineFacts m = archangel::rt::read_machine(cpu, root().string());
  const std::string line = archangel::rt::describe_machine(m, cpu);
  for (const auto& s : archangel::rt::machine_shortfalls(m, cpu)) {
    if (line.find(s) == std::string::npos) std::abort();
  }
  if (cpu < 0 && !m.irqs_on_control.empty()) std::abort();  // only a pinned control CPU is judged
  return 0;
}
