#pragma once

namespace pmpc::sim::detail {

/// Initialises ODE once per process and its per-thread data for the calling thread. Every object
/// that creates ODE worlds, spaces or geoms calls this first.
void ensureOdeInitialised();

}  // namespace pmpc::sim::detail
