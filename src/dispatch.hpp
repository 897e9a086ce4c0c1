#pragma once
/// Runtime dispatch of the integration's hot paths to the CPU the library runs on.
///
/// `SALTUS_DISPATCH` before a function definition compiles it twice, for x86-64-v3 (AVX2 and
/// FMA) and for the build's own target, and the loader picks the first of the two the CPU
/// supports when the program starts (GCC's target_clones, through an IFUNC). There is no
/// x86-64-v4 (AVX-512) clone: docs/performance.md (the whole paper jump) gives the reason.
/// Each clone is flattened: everything it calls whose body is visible (the dynamics templates,
/// Eigen) is inlined into it and so compiled for that instruction set, while the functions
/// outside stay as the build made them. No layout changes: Eigen's alignment and packet types
/// are those of the build's target in every clone.
///
/// On in GCC builds for x86-64 Linux unless the library is compiled for the machine's CPU
/// (SALTUS_NATIVE) or SALTUS_RUNTIME_DISPATCH is off, which defines SALTUS_NO_RUNTIME_DISPATCH.
/// The clones' results differ from the default code's in the last bits (fused multiply-adds).

/// SALTUS_DISPATCHING: 1 where SALTUS_DISPATCH makes the clones, else 0.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(SALTUS_NO_RUNTIME_DISPATCH)
#define SALTUS_DISPATCHING 1
#else
#define SALTUS_DISPATCHING 0
#endif

#if SALTUS_DISPATCHING
#define SALTUS_DISPATCH __attribute__((target_clones("arch=x86-64-v3", "default"), flatten))
#else
#define SALTUS_DISPATCH
#endif
