#pragma once
// Every fixed capacity of the system, in one place (STYLE 7). Exceeding one is a load-time error,
// never a run-time allocation: loaders and the configuration check against these constants and the
// hot path uses fixed-capacity containers sized by them.
#include <cstddef>
#include <cstdint>

namespace archangel::capacity {

// World model (what a WorldFrame can carry).
inline constexpr std::size_t kRobotsPerTeam = 16;
inline constexpr std::size_t kObstacles = 16;
inline constexpr std::size_t kCameras = 8;

// Robot clients one controller runs (both teams may be ours in a drill).
inline constexpr std::size_t kRobotClients = 16;

// Behaviour language and flat table. Indices are 32-bit; these bound a table file so that a
// hostile file cannot make the loader allocate without limit.
inline constexpr std::size_t kBehaviours = 4096;
inline constexpr std::size_t kStates = 65536;
inline constexpr std::size_t kPositions = 65536;
inline constexpr std::size_t kTests = 65536;
inline constexpr std::size_t kConditions = 65536;
inline constexpr std::size_t kActions = 65536;
inline constexpr std::size_t kTransitions = 65536;
inline constexpr std::size_t kDrawOps = 65536;
inline constexpr std::size_t kTargetLists = 64;
inline constexpr std::size_t kTargetsPerList = 32;
inline constexpr std::size_t kStringBytes = 1u << 22;
inline constexpr std::size_t kSourceFiles = 4096;
inline constexpr std::size_t kTableFileBytes = 64u << 20;

// Depth of the behaviour tree the engine descends in one cycle (root = depth 1).
inline constexpr std::size_t kBehaviourDepth = 16;
// Candidates whose activation one cycle reports, and draw primitives one cycle can emit.
inline constexpr std::size_t kReportedCandidates = 32;
inline constexpr std::size_t kDrawPerCycle = 64;

// XML input bounds (behaviour and configuration files are untrusted input).
inline constexpr std::size_t kXmlFileBytes = 4u << 20;
inline constexpr std::uint32_t kXmlDepth = 64;
inline constexpr std::uint32_t kXmlElements = 200000;
inline constexpr std::uint32_t kXmlAttributesPerElement = 32;
inline constexpr std::size_t kDiagnosticsPerFile = 100;

}  // namespace archangel::capacity
