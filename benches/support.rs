//! Shared helpers of the benches.

/// The allocator of the `tendon` binary, so that the benches time what the command runs
/// (benches/README.md, "The allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;
