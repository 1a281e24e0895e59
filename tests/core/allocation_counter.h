#pragma once
// The one replacement of the global operator new in smacore_tests (allocation_counter.cpp):
// it counts every call and forwards to malloc. A test reads the count before and after the
// code that must not touch the heap. A binary can hold only one replacement, so every
// no-allocation test of this binary shares this counter.
namespace sma::test {

long allocationCount();

} // namespace sma::test
