#pragma once
// Glint's frame with the default settings and with a variant, in turn (paired_frames.h):
// serial-root/ traces with the root's split in one pass on one thread instead of in parallel
// chunks (DacrtOptions::parallel_split_min_rays), whose best value depends on the host, and
// record-order/ flattens the records in id order instead of the spatial one (RecordOrder).

namespace glint::bench {

/// Registers the paired cases: serial-root/ for 2 to `cores` threads (a 1-thread frame never
/// chunks), record-order/ for 1 and `cores`.
void register_paired_options(int cores);

}  // namespace glint::bench
