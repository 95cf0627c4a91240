// Counting heap allocations in a test binary: the operator new of tests/support/allocation_counter.cpp, linked into
// the test binaries that assert "allocates nothing" (tests/CMakeLists.txt), counts while `g_counting` is set: the
// allocations, and the bytes they asked for (what a structure's construction takes, docs/swarm.md section 6.5).
#pragma once

#include <atomic>

extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;
extern std::atomic<long> g_allocated_bytes;
