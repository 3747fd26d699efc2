// Ctrl-C (SIGINT) of `beamtire run` and `beamtire sweep`: the handler only sets a flag;
// the run loop checks it between steps and the sweep between cases, so outputs are
// closed and run.json records "status": "interrupted" instead of the process dying
// mid-write. A second Ctrl-C ends the process at once (the default action is restored).
#pragma once

namespace bt::engine {

// Exit status of an interrupted command, as shells report a process ended by SIGINT.
inline constexpr int kInterruptedExitCode = 130;

// Installs the SIGINT handler (the program's run and sweep commands; not the Python
// module, whose interpreter has its own).
void install_interrupt_handler();
// True once SIGINT arrived.
bool interrupt_requested();

}  // namespace bt::engine
