#pragma once
// The process's memory, set up once at its start (docs/cli.md, "Speed of a run").

namespace wheelset::cli {

/// Grows the C heap once by 32 MB and asks the kernel for transparent huge pages there (madvise, where the system
/// allows them); freed memory stays in the heap, and blocks below 32 MB come from it instead of fresh mappings.
/// Every fresh 4 kB page costs a short run one page fault: ~10 us each on the 2-core virtual machine this is
/// measured on, where a 2 MB huge page costs ~150 us, about fifteen of them (bench/README.md, session 15). Without
/// huge pages (THP "never", a sanitizer's allocator) only the malloc settings take effect.
void prepare_heap();

}  // namespace wheelset::cli
