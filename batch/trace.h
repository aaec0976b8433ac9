// SPDX-License-Identifier: GPL-3.0-or-later
// Tracing a suspect copy to the licensee it was issued to, with a bound on
// the probability of accusing an innocent.
//
// The suspect is read once per method configuration found in the registry
// (method and extraction options). For each licensee holding a copy under
// that configuration, the soft values read are tested against the
// licensee's codeword with the soft-weighted agreement test of
// filters/kernels/crypto/detection.h: conditional on the magnitudes read, the
// signs of a copy that is not that licensee's are fair coins (the
// whitening argument of the detection p-value), so the weighted agreement
// has an exact null tail. A licensee's codeword is the same for every
// model of a configuration, so the hypotheses are the H (configuration,
// licensee) pairs tested, and the false-accusation probability of the
// best one is the union bound min(1, H * p_min): the chance that any
// innocent scores as well. The licensee is accused when that is at most
// --false-accusation.
//
// A private method's copy is read with the record of each candidate model
// (the registered shapes nearest the suspect's; in a catalogue larger than
// the candidates read, those the suspect registers onto best, see
// TraceSuspect), and each (model, licensee) read is a hypothesis. For the blind methods the model
// is identified to standardize the reading with its reference readings (the owner's, registered by
// the embed job): a suspect that matches no registered shape is read with the blind threshold 0.
#pragma once

#include "registry.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

class vtkPolyData;

namespace meshmark
{
constexpr double kDefaultFalseAccusation = 1e-6;
/// The soft-weighted test's weights are min(|soft|, kWeightCap). Soft
/// values are in units of the embedding's strength, and every method's
/// embedding moves a bit to read 1 and no further: a larger magnitude is
/// the mesh's own offset, not more of the mark. After an averaging
/// collusion the bits where the two codewords differ keep those offsets
/// (Cho's embedding leaves a bin that already lies beyond the margin), so
/// uncapped they outweigh the shared bits.
constexpr double kWeightCap = 1.0;

/// A mesh's size and shape summary, from its sanitized form. The
/// descriptor (scale, rotation and translation invariant): the area-weighted
/// second moments' eigenvalues over their sum, smallest first, and
/// area / diagonal^2. The pose: the bounding box and kPoseSamples
/// area-uniform surface samples where the mesh lies (a copy keeps its
/// original's pose, and a crop of it lies within the original's box, on
/// its surface, however far its moments moved).
struct ShapeSummary
{
  std::int64_t vertices = 0, faces = 0;
  double diagonal = 0, area = 0;
  std::vector<double> descriptor;
  std::vector<double> box;     // xmin, ymin, zmin, xmax, ymax, zmax (empty: none)
  std::vector<double> samples; // xyz interleaved (empty: none)
  /// The registry's "shape" member: {"moments": descriptor, "box", "samples"}.
  std::string DescriptorJson() const;
  /// A registry's "shape" text: that object, or the descriptor array alone
  /// of registries written before the pose (box and samples then empty).
  /// Members missing or not numbers leave their part empty (a descriptor
  /// value that is not a number becomes NaN).
  static ShapeSummary FromJson(const std::string& text);
};
inline constexpr std::size_t kPoseSamples = 64;
/// samples: false leaves them out (a suspect's are never compared).
ShapeSummary SummarizeShape(vtkPolyData* mesh, bool samples = true);
/// A descriptor's moment shares (its first three values; empty for one of
/// another length): what noise and quantization leave of it, where they
/// move the area ratio (a noised surface has more area).
std::vector<double> MomentShares(const std::vector<double>& descriptor);
/// Distance between two descriptors (the largest relative difference).
double ShapeDistance(const std::vector<double>& a, const std::vector<double>& b);

/// What the registry holds that tracing needs (loaded once, shared by workers).
struct MethodDescription;
struct TraceIndex;

struct TraceCatalogue
{
  std::vector<ModelRow> models;
  std::vector<LicenseeRow> licensees;
  std::vector<CopyRow> copies;
  std::vector<ReferenceRow> references;
  std::string root; // the registry's folder: copies' and records' paths are relative to it
  std::string key_fingerprint; // the registry's key ("" rows name it)
  std::string registry, head;  // the registry file and its head (SEQ:DIGEST), for reports
  /// The copies grouped and the shapes indexed (TraceIndex::Build): From
  /// builds it; a catalogue without it is indexed by each trace.
  std::shared_ptr<const TraceIndex> index;
  static TraceCatalogue From(const Registry& r);
};

/// The extraction's options of a copy's options (JSON object text, values
/// as text): the parameters both stages take that the embedding does not
/// write, bits and ecc. What a configuration is.
std::string ExtractionOptions(const MethodDescription& m, const std::string& copy_options);
/// The soft readings of a mesh under a configuration (GetSoftReadings);
/// record for a private method. ecc (if given) receives whether the
/// payload carries error correction. Throws as the extraction stage does.
std::vector<std::vector<double>> ReadSoftValues(const MethodDescription& m,
  const std::string& extraction_options,
  const std::string& key,
  const std::string& record,
  vtkPolyData* mesh,
  bool* ecc = nullptr);

struct LicenseeScore
{
  std::string licensee, method, options;
  std::string model;                       // a private method's: the model whose record read it
  double p_value = 1;                      // the smallest over the readings
  std::size_t agreeing_bits = 0, bits = 0; // of the reading with that p_value
  std::size_t readings = 1;                // readings tested: hypotheses for the union bound
  bool references = false;                 // standardized with the model's reference readings
  // Beyond Reed-Muller (more licensees than the largest block of the
  // payload has bits): the raw-bit distance counts of the issued codewords.
  std::shared_ptr<const std::vector<double>> neighbours;
};

/// The raw-bit distance counts of licensees 0..licensees-1's codewords
/// under `key` (DistanceCounts; with ecc, of their coded bits), or null
/// when the code stays within Reed-Muller (orthogonal codewords).
std::shared_ptr<const std::vector<double>> NeighbourCounts(const std::string& key,
  std::size_t licensees,
  std::size_t raw_bits,
  bool ecc);

/// The probability of accusing an innocent by accusing score s's licensee:
/// hypotheses x its p-value, and, beyond Reed-Muller, at least the bound
/// on its hard agreement (HardAccusationBound: a guilty licensee's near
/// codewords), with `readings` readings made. At most 1.
double AccusationProbability(const LicenseeScore& s, double hypotheses, double readings);

/// The owner's two reference readings of a model under one configuration:
/// the original marked with the reference pattern (bit i = 1 for even i)
/// and with its complement, each read back (the extraction's chosen
/// reading). They are marked by the issuer, never issued, and depend on
/// the key, the original and the method's options only, not on any
/// licensee's codeword.
struct ReferenceReadings
{
  std::vector<double> pattern, complement;
  bool Empty() const { return pattern.empty(); }
};
/// The reference pattern of n raw bits, as hex (n padded as BitsToHex does).
std::string ReferencePatternHex(std::size_t n, bool complement);
/// A reading standardized with the references (informed thresholds): bit
/// i's threshold is the midpoint t_i of the two references' values there
/// and its scale h_i half their distance, so the value is
/// (soft_i - t_i) / max(h_i, 1): a bit marked as in either reference reads
/// +1 or -1, and one where two averaged copies disagree reads near 0, even
/// where the original already lay beyond the margin (Cho's embedding
/// leaves such a bin as it is for one bit value, so the blind threshold 0
/// reads the original's offset there). A function of the suspect's and
/// the references' values only, so the null of the soft-weighted test
/// stands. Non-finite values read 0. Throws std::invalid_argument for
/// sizes that differ.
std::vector<double> StandardizeReading(const std::vector<double>& soft,
  const ReferenceReadings& references);

/// One extraction's readings (GetSoftReadings: soft values de-whitened,
/// one per raw bit, the chosen reading first, then the frame hypotheses it
/// did not choose) scored against each (licensee, codeword hex) with the
/// soft-weighted agreement test: each licensee's best reading, every
/// reading a hypothesis of the union bound (an averaging collusion halves
/// the mark, so the extraction's choice of frame may miss the one that
/// carries it). Method and options left empty. Throws
/// std::invalid_argument for readings of different sizes or none.
/// With references, every reading is first standardized with them.
std::vector<LicenseeScore> ScoreLicensees(const std::vector<std::vector<double>>& readings,
  const std::vector<std::pair<std::string, std::string>>& codewords,
  bool ecc,
  const ReferenceReadings& references = {});

/// One reading of the suspect a trace scored: what an accusation rests on
/// (trace --evidence).
struct TraceReading
{
  std::string method, options, key_fingerprint;
  std::string model;                     // a private method's: whose record read it
  std::string record, record_sha256;     // a private method's record, as authenticated
  bool references = false;               // standardized with the model's reference readings
  std::vector<std::vector<double>> soft; // the readings (chosen first), as read
  std::vector<std::string> licensees;    // tested
  std::size_t hypotheses = 0;
  double registration_fit = -1; // the ranking's fit of its model (-1: not ranked)
};

struct TraceResult
{
  std::string suspect;
  std::string suspect_sha256;
  std::optional<std::string> model; // the nearest registered model, if close
  double model_distance = -1;
  std::optional<std::string> licensee; // the accused, if any
  double false_accusation = 1;         // for the best licensee
  double threshold = kDefaultFalseAccusation;
  std::size_t hypotheses = 0;
  std::vector<LicenseeScore> scores;     // best first (at most 5)
  std::vector<LicenseeScore> all_scores; // every one, best first
  std::vector<std::string> skipped;      // configurations not tried, and why
  std::vector<TraceReading> readings;
  std::string registry_head;
  // Candidate models ranked by how well the suspect registers onto their
  // records' references (when more were registered than a trace reads).
  std::size_t ranked = 0;
  nlohmann::json ToJson() const;
  /// Everything the accusation (or its absence) rests on, for a third party:
  /// the suspect's sha256, the registry's head and the rows used, each
  /// reading's soft values and record, every hypothesis counted.
  nlohmann::json EvidenceJson(const TraceCatalogue& catalogue) const;
};

/// Models a trace reads for a private configuration at most (the nearest
/// shapes first), unless told otherwise.
inline constexpr std::size_t kTraceCandidates = 8;
/// When a configuration has more models than a trace reads, its this many
/// nearest shapes are ranked by registration: the suspect registered onto
/// each one's record reference (a reduced one, coarse), best fit first.
/// A crop or noise moves the shape summary (four numbers) past many
/// models of a large catalogue; the surface itself does not move.
inline constexpr std::size_t kRankedCandidates = 64;

/// Traces one suspect file with the keys given (the registry's, and those
/// that issued copies before a rotation: each copy is read with the key
/// whose fingerprint it names; copies of a key not given are skipped and
/// said so). A private method's copy is read with the records of the
/// `candidates` registered models whose shapes are nearest the suspect's
/// (the index), nearest first, until the best score accuses. When a
/// configuration has more models than that, the candidates are drawn
/// wider: the kRankedCandidates nearest shapes, the kRankedCandidates / 2
/// nearest in moment shares (MomentShares), and the models the suspect
/// lies on in its own pose (their box holds it, their pose samples lie on
/// its surface); they are ranked by how well the suspect registers onto
/// each one's record reference, and read best first while they fit (within
/// 10x the best fit and under 1 % of the diagonal), up to `candidates`;
/// the ranking reads no mark, only geometry. Every
/// planned candidate's licensees count as hypotheses, read or not (so a
/// cropped copy, whose shape summary moved, is still read with its
/// model's record, at a price the bound says). Each model is read with the
/// first of its records whose sha256 is the registry's; a record missing or
/// altered is reported, and when no candidate of a configuration had a
/// record left and nobody is accused, the trace fails (RunError, Input)
/// naming them. An accusation by a private method names, as `model`, the
/// model whose record read it. Throws RunError (Input for an unreadable
/// suspect), PipelineError, std::invalid_argument for a bad threshold or
/// no candidate.
TraceResult TraceSuspect(const std::string& path,
  const TraceCatalogue& catalogue,
  const std::vector<std::string>& keys,
  double false_accusation,
  std::size_t candidates = kTraceCandidates);
} // namespace meshmark
