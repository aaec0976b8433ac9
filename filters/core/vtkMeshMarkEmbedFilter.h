// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkEmbedFilter
 * @brief Base of every watermark embedding stage.
 *
 * It turns the payload into the N bits a method embeds (optional error
 * correction, then XOR with the key's whitening stream, see
 * payload_codec.h), calls the method, and builds the outputs:
 * - port 0: the watermarked mesh: the input's structure and arrays with
 *   moved points, nothing added (no trace of the mark);
 * - port 1 (only when Diagnostics is on): the same mesh with the arrays a
 *   person inspects (BinId, Displacement, DisplacementMagnitude) and field
 *   data naming method, N and strength. Never the key.
 */
#pragma once

#include "MeshMarkCoreModule.h"
#include "vtkMeshMarkMethodFilter.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

class MESHMARKCORE_EXPORT vtkMeshMarkEmbedFilter : public vtkMeshMarkMethodFilter
{
public:
  vtkTypeMacro(vtkMeshMarkEmbedFilter, vtkMeshMarkMethodFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Payload in hex, most significant bit of the first digit first.
  /// Default: empty (an error at run time).
  vtkSetStdStringFromCharMacro(PayloadHex);
  vtkGetCharFromStdStringMacro(PayloadHex);

  /// Number of raw embedded bits N. Default: 64.
  vtkSetMacro(NumberOfBits, int);
  vtkGetMacro(NumberOfBits, int);

  /// Fill output port 1 with diagnostic arrays. Default: off.
  vtkSetMacro(Diagnostics, bool);
  vtkGetMacro(Diagnostics, bool);
  vtkBooleanMacro(Diagnostics, bool);

  /// Bits of the last run whose embedding target could not be reached (for
  /// example a histogram bin with too few vertices): they will read as noise.
  vtkGetMacro(UnreachedBits, int);

protected:
  vtkMeshMarkEmbedFilter();
  ~vtkMeshMarkEmbedFilter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Checks the properties against the method's description before
  /// anything runs (method_domains.h): false after an error naming the
  /// domain. A method's class adds its own properties to the base's.
  virtual bool CheckProperties();

  struct EmbedOutput
  {
    std::vector<double> xyz;     // new coordinates
    std::vector<int> vertex_bin; // bin/strip/region of each vertex, -1 none
    int unreached_bits = 0;      // bits whose target the method could not reach

    // Name of the vertex_bin array ("BinId" unless the method says), and
    // further per-vertex diagnostic arrays (name, one value per vertex).
    std::string region_array;
    std::vector<std::pair<std::string, std::vector<double>>> extra_arrays;
    // Per-face diagnostic arrays (name, one value per face).
    std::vector<std::pair<std::string, std::vector<int>>> cell_arrays; // id arrays
  };
  /// The method: embed `bits` into the triangle mesh (xyz, tri) at
  /// StrengthUsed. Throw std::exception with a message on failure.
  virtual EmbedOutput EmbedBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    const std::vector<unsigned char>& bits) = 0;

  std::string PayloadHex;
  int NumberOfBits = 64;
  bool Diagnostics = false;
  int UnreachedBits = 0;

private:
  vtkMeshMarkEmbedFilter(const vtkMeshMarkEmbedFilter&) = delete;
  void operator=(const vtkMeshMarkEmbedFilter&) = delete;
};
