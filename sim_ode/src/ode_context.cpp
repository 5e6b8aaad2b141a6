#include "ode_context.h"

#include <ode/ode.h>

#include <cstdarg>
#include <mutex>
#include <stdexcept>
#include <type_traits>

// Debian's libode is built in double precision (precision.h defines dDOUBLE); everything in this
// library passes doubles straight through, so a single-precision ODE must not compile.
#ifndef dDOUBLE
#error "pmpc_sim needs a double-precision ODE (dDOUBLE)"
#endif
static_assert(std::is_same_v<dReal, double>, "pmpc_sim needs dReal == double");

namespace pmpc::sim::detail {

namespace {

// ODE reports internal errors through these hooks; the default aborts the process. Turning them
// into exceptions is not possible across ODE's C frames, so errors and debug traps abort with the
// message (they indicate a bug, not bad user input — inputs are validated before reaching ODE),
// while messages (warnings) are dropped.
void silentMessage(int /*errnum*/, const char* /*msg*/, va_list /*ap*/) {}

}  // namespace

void ensureOdeInitialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (dInitODE2(0) == 0) {
      throw std::runtime_error("ODE initialisation failed");
    }
    dSetMessageHandler(&silentMessage);
  });
  thread_local bool threadReady = false;
  if (!threadReady) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    threadReady = true;
  }
}

}  // namespace pmpc::sim::detail
