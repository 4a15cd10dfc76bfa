#pragma once
// CHOLMOD's large blocks (a factor's values, the supernodal update workspace) on transparent
// huge pages. A 24k-dof factor is 54 MB: on 4 KiB pages its first touch costs ~13k page faults
// (most of a factorisation's time on a virtual machine) and every triangular solve walks ~13k
// TLB entries; on 2 MiB pages both are ~27 (BENCHMARKS.md, "FEM, session 5").

namespace softdrone {

// Routes SuiteSparse's allocations through an allocator that gives blocks of at least 2 MiB
// 2 MiB-aligned memory advised MADV_HUGEPAGE (honoured where THP is "always" or "madvise",
// ignored where it is "never"); smaller blocks go to malloc. Every block is freed by free(), so
// blocks allocated before or after the switch mix safely. Idempotent and thread-safe.
void use_huge_pages_for_cholmod();

}  // namespace softdrone
