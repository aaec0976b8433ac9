// SPDX-License-Identifier: GPL-3.0-or-later
// Every array and field-data name MeshMark writes or reads, in one place
// (docs/paraview.md, "Arrays", lists each with its association, type and meaning).
#pragma once

namespace meshmark
{
namespace names
{
// Diagnostics of the embed stages (--inspect): point data.
constexpr const char* BinId = "BinId"; // also the normal bins' cell array
constexpr const char* Displacement = "Displacement";
constexpr const char* DisplacementMagnitude = "DisplacementMagnitude";
constexpr const char* StripId = "StripId"; // geodesic strip of a vertex, -1 none
constexpr const char* GeodesicRegion = "GeodesicRegion";
constexpr const char* OptimisedBin = "OptimisedBin"; // normal bins: the bin a vertex was moved for
constexpr const char* BitIndex = "BitIndex"; // normal bins (cells): the bit a face's bin carries
// Diagnostics: field data (never the key).
constexpr const char* Method = "WatermarkMethod";
constexpr const char* NumberOfBits = "WatermarkNumberOfBits";
constexpr const char* Strength = "WatermarkStrength";
// An attack's level series: the level and seed of the time step shown
// (field data of the attack's output).
constexpr const char* AttackLevel = "AttackLevel";
constexpr const char* AttackSeed = "AttackSeed";
// Extraction results: field data of the extract stage's output.
constexpr const char* ExtractedBits = "ExtractedBits";
constexpr const char* ExtractedSoft = "ExtractedSoft";
constexpr const char* ExtractedPayload = "ExtractedPayload";
constexpr const char* ExtractedDecodedOk = "ExtractedDecodedOk";
constexpr const char* ExtractedMessage = "ExtractedMessage";
constexpr const char* ExtractedBer = "ExtractedBER";
constexpr const char* ExtractedCorrelation = "ExtractedCorrelation";
constexpr const char* ExtractedPayloadOk = "ExtractedPayloadOk";
constexpr const char* DetectionPValue = "DetectionPValue";
constexpr const char* Detected = "Detected";
// Normal bins' registration of the suspect (field data of the extraction).
constexpr const char* RegistrationResidualPercent = "RegistrationResidualPercent";
constexpr const char* RegistrationInlierFraction = "RegistrationInlierFraction";
constexpr const char* RegistrationScale = "RegistrationScale";
constexpr const char* RegistrationMatrix = "RegistrationMatrix"; // 16 components, as extract --json
// Geodesic stages.
constexpr const char* GeodesicDistance = "GeodesicDistance";             // point data
constexpr const char* GeodesicSourceFace = "GeodesicSourceFace";         // field data
constexpr const char* GeodesicSourcePoint = "GeodesicSourcePoint";       // field data
constexpr const char* GeodesicSourceAttempts = "GeodesicSourceAttempts"; // field data
constexpr const char* GeodesicStripRange = "GeodesicStripRange";         // field data
constexpr const char* AlignmentMatrix = "AlignmentMatrix";               // field data, 4x4
constexpr const char* AlignmentSkewness = "AlignmentSkewness";
constexpr const char* AlignmentMass = "AlignmentMass";
constexpr const char* AlignmentSurfaceMoments = "AlignmentSurfaceMoments";
// Normal-bin stages.
constexpr const char* Normals = "Normals"; // cell data: oriented unit face normals
constexpr const char* OrientationFlipped = "OrientationFlipped"; // field data: faces flipped
constexpr const char* OrientationComponents = "OrientationComponents";
constexpr const char* OrientationNearTangent = "OrientationNearTangent";
constexpr const char* BinCentres = "BinCentres"; // field data
constexpr const char* BinRadii = "BinRadii";     // field data
constexpr const char* BinArea = "BinArea";       // histogram port: point data
constexpr const char* BinSelectedOrder = "BinSelectedOrder";
constexpr const char* BinEligible = "BinEligible";
// surface-private stages.
constexpr const char* SurfacePatch = "SurfacePatch"; // point data: the patch of a vertex
constexpr const char* SurfaceBump = "SurfaceBump"; // point data: the displacement along the normal
constexpr const char* SurfacePatchesRead = "SurfacePatchesRead";   // field data
constexpr const char* SurfaceSamplesMet = "SurfaceSamplesMet";     // field data
constexpr const char* GeodesicRegionsRead = "GeodesicRegionsRead"; // field data
// Comparison metrics: point data of the distorted mesh.
constexpr const char* SurfaceDistance = "SurfaceDistance";
constexpr const char* MSDM2Local = "MSDM2Local";
} // namespace names
} // namespace meshmark
