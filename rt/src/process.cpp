#include "archangel/rt/process.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "archangel/rt/posix.hpp"

namespace archangel::rt {

namespace {

std::string limit_text(rlim_t v) { return v == RLIM_INFINITY ? std::string("unlimited") : std::to_string(v); }

// Whether the effective capabilities include `cap` (capabilities(7); read from /proc so that no
// libcap is needed).
bool has_capability(int cap) {
  std::FILE* f = std::fopen("/proc/self/status", "re");
  if (f == nullptr) return false;
  char line[256];
  unsigned long long eff = 0;
  bool found = false;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "CapEff: %llx", &eff) == 1) {
      found = true;
      break;
    }
  }
  std::fclose(f);
  return found && ((eff >> cap) & 1ULL) != 0;
}

constexpr int kCapIpcLock = 14;

// Whether this thread may switch to SCHED_FIFO: try it at priority 1, then put things back.
bool try_fifo(std::string& why) {
  sched_param old{};
  int old_policy = 0;
  pthread_getschedparam(pthread_self(), &old_policy, &old);
  sched_param p{};
  p.sched_priority = 1;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (err != 0) {
    why = std::strerror(err);
    return false;
  }
  pthread_setschedparam(pthread_self(), old_policy, &old);
  return true;
}

}  // namespace

RealtimeReport prepare_process(const ProcessConfig& cfg) {
  RealtimeReport r;
  // Freed memory stays in the (locked) heap and large blocks do not come from fresh mmaps that
  // would fault on first touch (mallopt(3); cactus-rt does the same).
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
  if (cfg.lock_memory) {
    rlimit lim{};
    getrlimit(RLIMIT_MEMLOCK, &lim);
    const std::string advice = "page faults can delay the control thread. Run as root, grant CAP_IPC_LOCK, or raise "
                               "the limit (ulimit -l unlimited, LimitMEMLOCK=infinity in the systemd unit)";
    if (lim.rlim_cur != RLIM_INFINITY && !has_capability(kCapIpcLock)) {
      // MCL_FUTURE under a finite limit would make every allocation past it fail later, at run
      // time; better not to lock at all and say so.
      r.warnings.push_back("memory not locked (RLIMIT_MEMLOCK is " + limit_text(lim.rlim_cur) +
                           " bytes and the process lacks CAP_IPC_LOCK): " + advice);
    } else if (retry_eintr([] { return mlockall(MCL_CURRENT | MCL_FUTURE); }) == 0) {
      r.memory_locked = true;
    } else {
      r.warnings.push_back(errno_message("memory not locked (mlockall", errno) + "; RLIMIT_MEMLOCK is " +
                           limit_text(lim.rlim_cur) + " bytes): " + advice);
    }
  }
  if (cfg.prefault_heap_bytes > 0) {
    // Touch a block once so the heap grows now, not in the first cycles; it stays (M_TRIM_THRESHOLD).
    auto* block = static_cast<volatile char*>(std::malloc(cfg.prefault_heap_bytes));
    if (block != nullptr) {
      const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
      for (std::size_t i = 0; i < cfg.prefault_heap_bytes; i += page) block[i] = 0;
      std::free(const_cast<char*>(block));
    }
  }
  if (cfg.cpu_dma_latency_us >= 0) {
    // The request lasts while the file stays open: the descriptor is kept until the process ends.
    const int fd = retry_eintr([] { return ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC); });
    if (fd >= 0) {
      const std::int32_t us = cfg.cpu_dma_latency_us;
      r.dma_latency_held = retry_eintr([&] { return ::write(fd, &us, sizeof us); }) == static_cast<ssize_t>(sizeof us);
      if (!r.dma_latency_held) ::close(fd);
    }
    // Not there (a VM, a container) or not allowed: no warning, only a slower wake from idle.
  }
  std::string why;
  r.fifo_allowed = try_fifo(why);
  rlimit rt{};
  getrlimit(RLIMIT_RTPRIO, &rt);
  if (geteuid() == 0 || rt.rlim_cur == RLIM_INFINITY) {
    r.fifo_max_priority = sched_get_priority_max(SCHED_FIFO);
  } else {
    r.fifo_max_priority = static_cast<int>(rt.rlim_cur);
  }
  if (!r.fifo_allowed) {
    r.warnings.push_back("SCHED_FIFO not allowed (" + why + "; RLIMIT_RTPRIO is " + limit_text(rt.rlim_cur) +
                         "): the control and sender threads run best-effort under SCHED_OTHER and can be delayed "
                         "by any other process. Run as root, grant CAP_SYS_NICE, or raise RLIMIT_RTPRIO "
                         "(LimitRTPRIO=99 in the systemd unit; a container needs an RT budget)");
    r.fifo_max_priority = 0;
  }
  return r;
}

namespace {

// The CPUs of a kernel CPU list such as "0-3,6,8-9" (what is past a malformed item, or past
// CPU_SETSIZE, is left out).
cpu_set_t parse_cpu_list(const std::string& list) {
  cpu_set_t set;
  CPU_ZERO(&set);
  const char* at = list.c_str();
  while (*at != '\0') {
    char* end = nullptr;
    const long first = std::strtol(at, &end, 10);
    if (end == at || first < 0) break;
    long last = first;
    at = end;
    if (*at == '-') {
      last = std::strtol(at + 1, &end, 10);
      at = end;
    }
    for (long c = first; c <= last && c < CPU_SETSIZE; ++c) CPU_SET(static_cast<int>(c), &set);
    if (*at != ',') break;
    ++at;
  }
  return set;
}

// The CPUs of a kernel CPU mask in hex, 32-bit groups most significant first ("ff,00000003").
cpu_set_t parse_cpu_mask(const std::string& mask) {
  cpu_set_t set;
  CPU_ZERO(&set);
  int cpu = 0;
  for (auto it = mask.rbegin(); it != mask.rend() && cpu < CPU_SETSIZE; ++it) {
    if (*it == ',') continue;
    const char c = *it;
    int v = 0;
    if (c >= '0' && c <= '9') {
      v = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      v = c - 'a' + 10;
    } else if (c >= 'A' && c <= 'F') {
      v = c - 'A' + 10;
    } else {
      CPU_ZERO(&set);  // not a mask: say nothing rather than something wrong
      return set;
    }
    for (int bit = 0; bit < 4 && cpu + bit < CPU_SETSIZE; ++bit) {
      if (((v >> bit) & 1) != 0) CPU_SET(cpu + bit, &set);
    }
    cpu += 4;
  }
  return set;
}

bool in_cpu_list(const std::string& list, int cpu) {
  const cpu_set_t set = parse_cpu_list(list);
  return cpu >= 0 && cpu < CPU_SETSIZE && CPU_ISSET(cpu, &set);
}

// A CPU set as a kernel CPU list.
std::string cpu_list(const cpu_set_t& set) {
  std::string out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    int last = c;
    while (last + 1 < CPU_SETSIZE && CPU_ISSET(last + 1, &set)) ++last;
    out += (out.empty() ? "" : ",") + std::to_string(c) + (last > c ? "-" + std::to_string(last) : "");
    c = last;
  }
  return out;
}

// The first line of a file, without its newline; "" when there is none.
std::string first_line(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return {};
  char buf[512] = {};
  const bool read = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  std::string line = read ? buf : "";
  while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
  return line;
}

// Whether `word` stands alone in `text` (between spaces or at its ends).
bool has_word(const std::string& text, const std::string& word) {
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const auto end = at + word.size();
    if ((at == 0 || text[at - 1] == ' ') && (end == text.size() || text[end] == ' ')) return true;
  }
  return false;
}

// The numbered interrupts of /proc/interrupts whose effective affinity has `cpu` (a device's
// interrupt there takes the control thread's CPU for microseconds, at the device's pace), and the
// CPUs of its header ("CPU0 CPU1 ..."). A line is "  26:   0   2  IO-APIC  4-edge  ttyS0".
void read_irqs(const std::string& root, int cpu, MachineFacts& m) {
  std::ifstream in(root + "/proc/interrupts");
  if (!in) return;
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  bool header = true;
  // Whole lines, however long (a machine of many CPUs has a column of counts for each).
  for (std::string text; std::getline(in, text);) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (header) {  // "           CPU0       CPU1"
      header = false;
      for (auto at = text.find("CPU"); at != std::string::npos; at = text.find("CPU", at + 3)) {
        const long c = std::strtol(text.c_str() + at + 3, nullptr, 10);
        if (c >= 0 && c < CPU_SETSIZE) CPU_SET(static_cast<int>(c), &cpus);
      }
      continue;
    }
    const auto first = text.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    char* end = nullptr;
    const char* start = text.c_str() + first;
    const long number = std::strtol(start, &end, 10);
    if (end == start || *end != ':' || number < 0 || number > 1'000'000) continue;  // NMI, LOC, ...: not a device's
    const std::string dir = root + "/proc/irq/" + std::to_string(number);
    std::string routed = first_line(dir + "/effective_affinity_list");
    if (routed.empty()) routed = first_line(dir + "/smp_affinity_list");
    if (!in_cpu_list(routed, cpu)) continue;
    const auto last = text.find_last_of(' ');
    m.irqs_on_control.push_back({static_cast<int>(number), last == std::string::npos ? "" : text.substr(last + 1)});
  }
  m.irq_cpus = cpu_list(cpus);
}

}  // namespace

MachineFacts read_machine(int control_cpu, const std::string& root) {
  MachineFacts m;
  m.kernel = first_line(root + "/proc/sys/kernel/osrelease");
  const std::string version = first_line(root + "/proc/sys/kernel/version");  // "#1 SMP PREEMPT_RT Debian ..."
  for (const char* p : {"PREEMPT_RT", "PREEMPT_DYNAMIC", "PREEMPT"}) {
    if (has_word(version, p)) {
      m.preemption = p;
      break;
    }
  }
  m.preempt_rt = first_line(root + "/sys/kernel/realtime") == "1" || m.preemption == "PREEMPT_RT";
  if (m.preempt_rt) m.preemption = "PREEMPT_RT";
  m.isolated = first_line(root + "/sys/devices/system/cpu/isolated");
  m.nohz_full = first_line(root + "/sys/devices/system/cpu/nohz_full");
  if (m.nohz_full == "(null)") m.nohz_full.clear();  // a kernel that can have it, without it
  m.cpuidle = first_line(root + "/sys/devices/system/cpu/cpuidle/current_driver");
  const std::string cpu_dir = root + "/sys/devices/system/cpu/cpu" + std::to_string(std::max(control_cpu, 0));
  m.governor = first_line(cpu_dir + "/cpufreq/scaling_governor");
  if (control_cpu >= 0 && control_cpu < CPU_SETSIZE) {
    // The other hardware threads of the control CPU's core (SMT, hyper-threading).
    cpu_set_t siblings = parse_cpu_list(first_line(cpu_dir + "/topology/thread_siblings_list"));
    CPU_CLR(control_cpu, &siblings);
    m.smt_siblings = cpu_list(siblings);
  }
  m.irq_default = cpu_list(parse_cpu_mask(first_line(root + "/proc/irq/default_smp_affinity")));
  if (control_cpu >= 0 && control_cpu < CPU_SETSIZE) read_irqs(root, control_cpu, m);
  return m;
}

std::vector<std::string> machine_shortfalls(const MachineFacts& m, int control_cpu, const char* pin_with) {
  std::vector<std::string> out;
  if (!m.kernel.empty() && !m.preempt_rt) out.emplace_back("not PREEMPT_RT");
  const std::string n = std::to_string(control_cpu);
  if (control_cpu < 0) {
    out.push_back(std::string("the control thread on no CPU of its own (") + pin_with + ")");
  } else if (!in_cpu_list(m.isolated, control_cpu)) {
    out.push_back("cpu " + n + " not isolated (isolcpus=" + n + ")");
  } else if (!in_cpu_list(m.nohz_full, control_cpu)) {
    out.push_back("cpu " + n + " not tickless (nohz_full=" + n + ")");
  }
  // The CPUs new interrupts go to, parsed once: is the control CPU among them, and which are the others.
  cpu_set_t others = parse_cpu_list(m.irq_default);
  if (control_cpu >= 0 && control_cpu < CPU_SETSIZE && CPU_ISSET(control_cpu, &others)) {
    CPU_CLR(control_cpu, &others);
    const std::string rest = cpu_list(others);
    out.push_back("interrupts on cpu " + n + " (irqaffinity=" + (rest.empty() ? std::string("another cpu") : rest) +
                  ")");
  }
  if (control_cpu >= 0 && !m.irqs_on_control.empty()) {
    // Where to send them: the CPUs that take the others' ("0", "0,2-3"), else some other CPU.
    cpu_set_t rest = parse_cpu_list(m.irq_cpus);
    if (control_cpu < CPU_SETSIZE) CPU_CLR(control_cpu, &rest);
    const std::string to = CPU_COUNT(&rest) > 0 ? cpu_list(rest) : std::string("another cpu");
    constexpr std::size_t kNamed = 4;
    std::string named;
    for (std::size_t k = 0; k < m.irqs_on_control.size() && k < kNamed; ++k) {
      const auto& irq = m.irqs_on_control[k];
      named += (k == 0 ? "" : ", ") + std::to_string(irq.number) + (irq.name.empty() ? "" : " " + irq.name);
    }
    if (m.irqs_on_control.size() > kNamed) named += " and " + std::to_string(m.irqs_on_control.size() - kNamed) + " more";
    const std::size_t count = m.irqs_on_control.size();
    out.push_back(std::to_string(count) + (count == 1 ? " interrupt" : " interrupts") + " routed to cpu " + n + ": " +
                  named + " (echo " + to + " > /proc/irq/N/smp_affinity_list; those that refuse: isolcpus=managed_irq," +
                  n + ")");
  }
  if (!m.smt_siblings.empty()) {
    out.push_back("cpu " + n + " shares its core with cpu " + m.smt_siblings + " (nosmt, or SMT off in the firmware)");
  }
  if (m.cpuidle == "none") out.emplace_back("cpuidle none: an idle CPU halts (idle=poll on a virtual machine)");
  if (!m.governor.empty() && m.governor != "performance") out.push_back("governor " + m.governor + " (performance)");
  return out;
}

std::string describe_facts(const MachineFacts& m) {
  std::string out = "kernel " + (m.kernel.empty() ? std::string("unknown") : m.kernel);
  if (!m.preemption.empty()) out += " " + m.preemption;
  out += ", isolated cpus " + (m.isolated.empty() ? std::string("none") : m.isolated);
  if (!m.nohz_full.empty()) out += ", nohz_full " + m.nohz_full;
  if (!m.irq_default.empty()) out += ", interrupts on cpus " + m.irq_default;
  out += ", cpuidle " + (m.cpuidle.empty() ? std::string("unknown") : m.cpuidle);
  out += m.governor.empty() ? std::string(", no frequency scaling") : ", governor " + m.governor;
  return out;
}

std::string describe_machine(const MachineFacts& m, int control_cpu, const char* pin_with) {
  std::string out = describe_facts(m);
  const auto shortfalls = machine_shortfalls(m, control_cpu, pin_with);
  for (std::size_t k = 0; k < shortfalls.size(); ++k) {
    out += (k == 0 ? "; unlike a control PC (docs/deployment.md section 2): " : ", ") + shortfalls[k];
  }
  return out;
}

std::optional<CpuProblem> cpu_unusable(int cpu) {
  if (cpu < 0) return std::nullopt;  // not pinned
  const std::string n = std::to_string(cpu);
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  if (cpus > 0 && cpu >= cpus) {
    return CpuProblem{"not on this machine", "this machine has CPUs 0.." + std::to_string(cpus - 1)};
  }
  if (cpu >= CPU_SETSIZE) {
    return CpuProblem{"not on this machine", "CPU " + n + " is beyond what a CPU set holds (" +
                                                 std::to_string(CPU_SETSIZE) + ")"};
  }
  if (const std::string online = first_line("/sys/devices/system/cpu/online");
      !online.empty() && !in_cpu_list(online, cpu)) {
    return CpuProblem{"offline", "CPU " + n + " is offline (online: " + online + "; `echo 1 > /sys/devices/system/cpu/cpu" +
                                     n + "/online` brings it back)"};
  }
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0 && !CPU_ISSET(static_cast<unsigned>(cpu), &allowed)) {
    return CpuProblem{"not allowed to this process",
                      "this process may not run on CPU " + n + " (only on " + cpu_list(allowed) +
                          ": a cpuset, taskset or systemd CPUAffinity= leaves it out)"};
  }
  return std::nullopt;
}

std::vector<std::string> apply_thread_policy(const ThreadPolicy& p, bool fifo_allowed) {
  std::vector<std::string> warnings;
  if (!p.name.empty()) {
    const std::string name = p.name.substr(0, 15);
    pthread_setname_np(pthread_self(), name.c_str());
  }
  const std::string who = "thread '" + p.name + "'";
  if (p.cpu >= 0) {
    if (const auto problem = cpu_unusable(p.cpu)) {
      warnings.push_back(who + ": not pinned to CPU " + std::to_string(p.cpu) + ": " + problem->text);
    } else {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<unsigned>(p.cpu), &set);
      if (const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set); err != 0) {
        warnings.push_back(who + ": " + errno_message("not pinned to CPU " + std::to_string(p.cpu), err));
      }
    }
  }
  if (p.priority > 0 && fifo_allowed) {
    sched_param sp{};
    sp.sched_priority = p.priority;
    if (const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); err != 0) {
      warnings.push_back(who + ": " + errno_message("SCHED_FIFO priority " + std::to_string(p.priority) + " refused",
                                                   err) +
                         "; it runs under SCHED_OTHER");
    }
  }
  return warnings;
}

void prefault_stack(std::size_t bytes) noexcept {
  // A variable-length region on this frame, written page by page; volatile so it is not elided.
  constexpr std::size_t kChunk = 4096;
  volatile unsigned char probe[kChunk];
  probe[0] = 0;
  if (bytes > kChunk) prefault_stack(bytes - kChunk);
  probe[kChunk - 1] = probe[0];
}

}  // namespace archangel::rt
