// The attributes every child process of rasterproof is started with (an exec target's program,
// the gate's workers): a process group of its own (a signal to its group reaches it and its
// children, and a Ctrl-C at the terminal does not), every signal at its default disposition and
// none blocked, whatever the parent had. And the groups of the exec target's programs running
// now, which a process ending at once on a second stop signal kills (gate/pool.cpp); the gate's
// workers are killed by the pool on the first.
#pragma once

#include <signal.h>
#include <spawn.h>

#include <array>
#include <atomic>

namespace rasterproof::targets {

// Initialises `attr` (the caller destroys it with posix_spawnattr_destroy).
inline void init_child_spawn_attributes(posix_spawnattr_t& attr) {
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t all, none;
  sigfillset(&all);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setsigmask(&attr, &none);
}

// The live children's process groups (a group's id is its leader's pid); lock-free atomics, so
// kill_child_groups() may run in a signal handler.
inline std::array<std::atomic<pid_t>, 16> g_child_groups{};

inline void add_child_group(pid_t group) {
  for (auto& slot : g_child_groups) {
    pid_t none = 0;
    if (slot.compare_exchange_strong(none, group)) return;
  }
}
// Called once the group's leader is reaped (before its pid may be reused).
inline void remove_child_group(pid_t group) {
  for (auto& slot : g_child_groups) {
    pid_t g = group;
    if (slot.compare_exchange_strong(g, 0)) return;
  }
}
// SIGKILL to every live child's group; async-signal-safe.
inline void kill_child_groups() {
  for (auto& slot : g_child_groups)
    if (const pid_t g = slot.load(); g > 0) kill(-g, SIGKILL);
}

}  // namespace rasterproof::targets
