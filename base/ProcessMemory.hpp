// Keeps the memory an increment frees inside the process. With glibc's defaults every large
// temporary of an increment (a dense condensed matrix of some 100 kB, a serialised message, the
// interface system's triplets) is mmapped, zeroed page by page on first touch and unmapped
// again; in a virtual machine those system calls and page faults cost a large share of a
// process's time (docs/performance.md, "Design choices").
// Called once at the start of every process's main (and of the in-process benchmark).
#pragma once

namespace flexdie {

void retainFreedMemory();

}  // namespace flexdie
