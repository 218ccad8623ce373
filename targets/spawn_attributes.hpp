// The attributes every child process of rasterproof is started with (an exec target's program,
// the gate's workers): a process group of its own (a signal to its group reaches it and its
// children, and a Ctrl-C at the terminal does not), every signal at its default disposition and
// none blocked, whatever the parent had.
#pragma once

#include <signal.h>
#include <spawn.h>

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

}  // namespace rasterproof::targets
