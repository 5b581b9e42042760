// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file shard_merge.h
/// koopinv db merge: the parts of a sharded study (koopinv run --shard I/N, one shard file each)
/// assembled into complete runs, stored as if one process had computed them.
///
///     read every part of every input; group the parts by (study, seed), in the order the runs
///       first appear in the inputs
///     for each run: the parts agree on the study document (byte-equal text), the code version,
///       the shard count N and the entry count E; no shard I/N is in two parts; every position
///       0..E-1 is in exactly one part
///     in ONE transaction over OUT, for each run: refuse when OUT already holds it (same
///       document, seed and code version); load its parts with their series, put the entries in
///       position order and store the run with the merged provenance
///
/// The entries' rows are written by the one writer of runs (RunDatabase), from the values read
/// back to the bit, so K, the singular values, the metrics, the series and the study document
/// of a merged run are byte-identical to those a single process stores. A shard that computed
/// none of a run's cases may store a part without entries or none: completeness is decided by
/// the positions. Provenance of a merged run: started = the earliest start and finished = the
/// latest finish of the parts with entries, wall_seconds = finished - started, compute_seconds
/// = the sum, threads = the most, code_dirty when one part's was, host and the library versions
/// = the distinct values, sorted, joined by ", ", command = the merge's, merged_from = N; the
/// source is the first shard's.

#include <cstdint>
#include <vector>

#include <QString>
#include <QStringList>

namespace koopinv::app {

/// One run assembled by mergeShards.
struct MergedRun {
  std::int64_t id = 0;  ///< in OUT
  QString study;
  std::uint64_t seed = 0;
  int shards = 0;  ///< N
};

/// Assembles the parts in the shard files `inputs` into complete runs stored in `out` (new, or a
/// database of complete runs), all in one transaction. Every refusal is an InputError naming the
/// file (or the run) and the field; OUT is then left as it was, and is not created when it did
/// not exist. `command` is the merge's command line, recorded with each run.
std::vector<MergedRun> mergeShards(const QString& out, const QStringList& inputs, const QString& command);

}  // namespace koopinv::app
