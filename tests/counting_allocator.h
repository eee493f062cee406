#pragma once

// Heap allocation counting for the no-allocation-after-warm-up tests. Linking
// tests/counting_allocator.cc into a test binary replaces every global operator new and delete
// of that binary with malloc/free versions that count each allocation; a binary links it at most
// once (the replacements are program-wide).

namespace rsim::testing {

// Allocations through any global operator new since the program started. Thread-safe.
long HeapAllocations();

}  // namespace rsim::testing
