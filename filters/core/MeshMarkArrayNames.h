// SPDX-License-Identifier: GPL-3.0-or-later
// Every array and field-data name MeshMark writes, in one place.
#pragma once

namespace meshmark
{
namespace names
{
// Diagnostics (--inspect): point data.
constexpr const char* BinId = "BinId";
constexpr const char* Displacement = "Displacement";
constexpr const char* DisplacementMagnitude = "DisplacementMagnitude";
// Diagnostics: field data (never the key).
constexpr const char* Method = "WatermarkMethod";
constexpr const char* NumberOfBits = "WatermarkNumberOfBits";
constexpr const char* Strength = "WatermarkStrength";
// Extraction results: field data of the extract stage's output.
constexpr const char* ExtractedBits = "ExtractedBits";
constexpr const char* ExtractedSoft = "ExtractedSoft";
constexpr const char* ExtractedPayload = "ExtractedPayload";
constexpr const char* ExtractedDecodedOk = "ExtractedDecodedOk";
constexpr const char* ExtractedBer = "ExtractedBER";
constexpr const char* ExtractedCorrelation = "ExtractedCorrelation";
constexpr const char* ExtractedPayloadOk = "ExtractedPayloadOk";
} // namespace names
} // namespace meshmark
