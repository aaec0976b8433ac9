// SPDX-License-Identifier: GPL-3.0-or-later
// geodesic-private: ProVar's strips read with the owner's record, so that
// a cropped or re-posed copy is read where the blind reading loses its
// synchronisation. The surface is split into K regions, the geodesic
// Voronoi cells of K sources spread along the first principal axis and
// kept in the record (original pose); each region carries the whole
// payload in its own N strips, between the distance range it had on the
// marked original (kept too). The reading registers the suspect to the
// original's pose (registration.h), marches from each recorded source that
// still lies on it, assigns every vertex to its nearest source, reads each
// region's strips between their recorded bounds and averages the regions'
// soft values per bit; a strip with fewer than 4 vertices counts 0. The
// copy's distances are divided by a scale lambda in [0.9, 1.1] chosen per
// region by the strips' confidence (magnitudes only), since noise and
// resampling lengthen the marching's distances; the region's own range, as
// the blind reading takes it, is a candidate too.
//
// Measured before this method existed (bunny00 and armadillo, 64 bits,
// one region from the blind source, the strips' recorded bounds): crops of
// 10, 30 and 50 % read a BER of 0-0.03 whenever the source survived the
// crop, against 0.41-0.64 for the blind reading.
#pragma once

#include "geodesic_sync.h"
#include "geodesic_watermark.h"
#include "geometry/fast_marching.h"
#include "geometry/registration.h"
#include "mesh/mesh_types.h"

#include <array>
#include <string>
#include <vector>

namespace meshmark
{
constexpr double kPrivateGeodesicDefaultStrength = 0.7;
constexpr std::size_t kPrivateGeodesicMaxRegions = 16;

struct GeodesicPrivateRecord
{
  RegistrationReference reference;
  std::vector<std::array<double, 3>> sources; // K sources, original pose
  std::vector<std::array<double, 2>> ranges;  // K strip ranges (dmin, dmax)
  std::size_t bits = 0;                       // N
  double strength = 0;
  double trim = 0.01;
  std::size_t vertices = 0, faces = 0;
};

/// The record as signed JSON text ("mac": HMAC-SHA-256 under a subkey of
/// the secret key, purpose "geodesic-record-mac"; never the key).
std::string WriteGeodesicRecord(const GeodesicPrivateRecord& r, const std::string& key);
/// Parse, authenticate and check. Throws InputError with a reason.
GeodesicPrivateRecord ReadGeodesicRecord(const std::string& text, const std::string& key);

/// K sources on the surface: the closest points to the moment centre
/// shifted along e1 to the middles of K equal slices of the mesh's extent.
std::vector<SurfacePoint> PrivateGeodesicSources(const TriMeshView& mesh, std::size_t regions);

/// Region of each vertex: the source of smallest distance (distances: one
/// vector per source; -1 where every one is infinite). Ties go to the
/// lower source.
std::vector<int> NearestSourceRegions(const std::vector<std::vector<double>>& distances);

struct GeodesicPrivateEmbedResult
{
  std::vector<double> xyz;
  std::vector<int> region_of, strip_of; // per vertex, -1 outside
  GeodesicPrivateRecord record;         // without the registration reference
  std::size_t strips_unreached = 0;     // over all regions (up to K N)
  // Bits (of N) whose soft value averaged over the regions, as the
  // reading combines them, is short of half the strength on the result
  // (the criterion a strip is held to).
  std::size_t bits_unreached = 0;
};

/// Embeds bits (N = assignment.size()) in every region, region after
/// region. options.statistic is ProVar's; options.region is ignored.
/// Throws InputError when a region has too few vertices for N strips.
GeodesicPrivateEmbedResult GeodesicPrivateEmbed(const TriMeshView& mesh,
  const std::vector<std::uint8_t>& bits,
  const std::vector<std::size_t>& assignment,
  GeodesicOptions options,
  std::size_t regions);

struct GeodesicPrivateReading
{
  std::vector<double> soft;             // N, the regions' mean
  std::vector<int> region_of, strip_of; // per vertex of the suspect
  std::size_t regions_read = 0;         // sources found on the suspect
  std::vector<double> lambda; // per region read: the distance scale chosen (0: its own range)
  int source_moves = 0;       // moves of the sources' search, over the regions
};

/// Reads a suspect already in the original's pose (the caller registers
/// it). A recorded source farther than max_offset from the suspect's
/// surface counts as cropped away. Each source is refined by the compass
/// search (search.max_reads readings per region; 0: none).
GeodesicPrivateReading GeodesicPrivateRead(const TriMeshView& posed,
  const GeodesicPrivateRecord& record,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& options,
  double max_offset,
  const SourceSearchOptions& search = SourceSearchOptions{ 0 });
} // namespace meshmark
