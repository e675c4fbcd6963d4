#pragma once
// Glint's frame with the default DacrtOptions and with a variant, in turn (paired_frames.h),
// for the options whose best value depends on the host: serial-root/ traces with the root's
// split in one pass on one thread instead of in parallel chunks
// (DacrtOptions::parallel_split_min_rays).

namespace glint::bench {

/// Registers the paired cases for 2 to `cores` threads (a 1-thread frame never chunks).
void register_paired_options(int cores);

}  // namespace glint::bench
