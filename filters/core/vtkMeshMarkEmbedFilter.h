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
#include "vtkPolyDataAlgorithm.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

class MESHMARKCORE_EXPORT vtkMeshMarkEmbedFilter : public vtkPolyDataAlgorithm
{
public:
  vtkTypeMacro(vtkMeshMarkEmbedFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The secret key: a key file whose bytes are the key (one trailing
  /// newline stripped, as the command reads --key-file; read when the stage
  /// runs, so that a state file saves only its name), else the bytes set
  /// (SetKeyBytes, from C++), else MESHMARK_KEY. Default: none (an error at run time).
  vtkSetStdStringFromCharMacro(KeyFile);
  vtkGetCharFromStdStringMacro(KeyFile);
  /// The key as text (kept for scripts; prefer KeyFile, a text key would be
  /// saved in a state file).
  void SetKeyText(const char* key);
#ifndef __VTK_WRAP__
  /// The key as raw bytes (may hold any byte).
  void SetKeyBytes(const std::string& key);
#endif

  /// Payload in hex, most significant bit of the first digit first.
  /// Default: empty (an error at run time).
  vtkSetStdStringFromCharMacro(PayloadHex);
  vtkGetCharFromStdStringMacro(PayloadHex);

  /// Number of raw embedded bits N. Default: 64.
  vtkSetClampMacro(NumberOfBits, int, 1, 4096);
  vtkGetMacro(NumberOfBits, int);

  /// Error correction (CRC-16 + rate-1/2 convolutional code): the payload
  /// then has N/2 - 22 bits. Default: off.
  vtkSetMacro(ErrorCorrection, bool);
  vtkGetMacro(ErrorCorrection, bool);
  vtkBooleanMacro(ErrorCorrection, bool);

  /// Method strength (its meaning and domain are the method's, see
  /// `meshmark methods`). Default: the method's default strength (0 also
  /// means it). A value outside (0, the method's maximum] fails the run.
  vtkSetMacro(Strength, double);
  vtkGetMacro(Strength, double);

  /// The strength the last run used: Strength, or the method's default
  /// when Strength is 0.
  vtkGetMacro(StrengthUsed, double);

  /// Fill output port 1 with diagnostic arrays. Default: off.
  vtkSetMacro(Diagnostics, bool);
  vtkGetMacro(Diagnostics, bool);
  vtkBooleanMacro(Diagnostics, bool);

  /// Bits of the last run whose embedding target could not be reached (for
  /// example a histogram bin with too few vertices): they will read as noise.
  vtkGetMacro(UnreachedBits, int);

  /// Method name as the command line spells it ("cho-mean", ...): the
  /// key of its description (method_description.h).
  virtual const char* GetMethodName() = 0;

protected:
  vtkMeshMarkEmbedFilter();
  ~vtkMeshMarkEmbedFilter() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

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

  /// Sets Strength to the method's default strength (from a constructor,
  /// previous_method null), or, when the method changes (SetVariant), to
  /// the new method's default if it was the previous method's.
  void FollowDefaultStrength(const char* previous_method);
  /// Sets a two-variant method's Variant (clamped to 0 or 1), the strength
  /// following the new variant's default unless it was set.
  void ChangeVariant(int& variant, int value);

  std::string KeyBytes, KeyFile;
  std::string Key; // resolved when the stage runs
  std::string PayloadHex;
  int NumberOfBits = 64;
  bool ErrorCorrection = false;
  double Strength = 0.0;
  double StrengthUsed = 0.0;
  bool Diagnostics = false;
  int UnreachedBits = 0;

private:
  vtkMeshMarkEmbedFilter(const vtkMeshMarkEmbedFilter&) = delete;
  void operator=(const vtkMeshMarkEmbedFilter&) = delete;
};
