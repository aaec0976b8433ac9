// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkExtractFilter
 * @brief Base of every blind watermark extraction stage.
 *
 * Calls the method for one soft value per embedded bit, removes the key's
 * whitening stream, optionally decodes the error-correcting layer, and
 * publishes the result both through getters and as field data of its output
 * (ExtractedBits, ExtractedSoft, ExtractedPayload, ExtractedDecodedOk; with
 * an expected payload also ExtractedBER, ExtractedCorrelation,
 * ExtractedPayloadOk), with the per-vertex BinId the method used. The
 * output is for inspection, not the watermarked mesh. A failure (bad input,
 * a parameter outside its domain) is a vtkErrorMacro and RequestData
 * returns 0.
 */
#pragma once

#include "MeshMarkCoreModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

class vtkFieldData;

class MESHMARKCORE_EXPORT vtkMeshMarkExtractFilter : public vtkPolyDataAlgorithm
{
public:
  vtkTypeMacro(vtkMeshMarkExtractFilter, vtkPolyDataAlgorithm);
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

  /// Number of raw embedded bits N. Default: 64 (a private method: 0, the
  /// owner's record's).
  vtkSetClampMacro(NumberOfBits, int, 0, 4096);
  vtkGetMacro(NumberOfBits, int);

  /// Decode the error-correcting layer. Default: off.
  vtkSetMacro(ErrorCorrection, bool);
  vtkGetMacro(ErrorCorrection, bool);
  vtkBooleanMacro(ErrorCorrection, bool);

  /// The strength used at embedding; it only scales the soft values (a soft
  /// value of +-1 means the embedded strength). Default: the method's
  /// default strength (a private method: 0, the record's).
  vtkSetMacro(Strength, double);
  vtkGetMacro(Strength, double);
  /// The strength the last run scaled the soft values by.
  vtkGetMacro(StrengthUsed, double);

  /// The payload (hex) that was embedded, if known: the run then also
  /// measures the BER, the correlation and whether the payload read is it.
  /// Default: empty (nothing compared).
  vtkSetStdStringFromCharMacro(ExpectedPayloadHex);
  vtkGetCharFromStdStringMacro(ExpectedPayloadHex);

  virtual const char* GetMethodName() = 0;

  /// Results, valid after Update.
  std::string GetBitsString() const
  {
    return this->Bits;
  }
  std::string GetPayloadHex() const
  {
    return this->Payload;
  }
  bool GetDecodedOk() const
  {
    return this->DecodedOk;
  }
  /// The number of bits read (N).
  int GetNumberOfBitsRead() const
  {
    return static_cast<int>(this->Bits.size());
  }
  /// With an expected payload: the raw bit error rate (against the payload,
  /// or its encoding with error correction), the correlation of the raw
  /// bits (+-1), and whether the payload read is the expected one.
  bool GetCompared() const
  {
    return this->Compared;
  }
  double GetBitErrorRate() const
  {
    return this->Ber;
  }
  double GetCorrelation() const
  {
    return this->Correlation;
  }
  bool GetPayloadOk() const
  {
    return this->PayloadOk;
  }
#ifndef __VTK_WRAP__
  const std::vector<double>& GetSoft() const
  {
    return this->Soft;
  }
#endif

protected:
  vtkMeshMarkExtractFilter();
  ~vtkMeshMarkExtractFilter() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  struct ExtractOutput
  {
    std::vector<double> soft; // one per bit, > 0 means the embedded bit was 1
    std::vector<int> vertex_bin;
    // Name of the vertex_bin array ("BinId" unless the method says), and
    // further per-vertex diagnostic arrays (name, one value per vertex).
    std::string region_array;
    std::vector<std::pair<std::string, std::vector<double>>> extra_arrays;
    // Per-face diagnostic arrays (name, one value per face).
    std::vector<std::pair<std::string, std::vector<int>>> cell_arrays; // id arrays
  };
  /// A method's further results as field data of the output (default: none).
  virtual void AddResultFields(vtkFieldData*) {}
  virtual ExtractOutput ExtractBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    std::size_t nbits) = 0;

  /// Sets Strength to the method's default strength (from a constructor,
  /// previous_method null), or, when the method changes (SetVariant), to
  /// the new method's default if it was the previous method's.
  void FollowDefaultStrength(const char* previous_method);
  /// Sets a two-variant method's Variant (clamped to 0 or 1), the strength
  /// following the new variant's default unless it was set.
  void ChangeVariant(int& variant, int value);

  std::string KeyBytes, KeyFile;
  std::string Key; // resolved when the stage runs
  int NumberOfBits = 64;
  bool ErrorCorrection = false;
  double Strength = 0.0;
  double StrengthUsed = 0.0;
  std::string ExpectedPayloadHex;

private:
  vtkMeshMarkExtractFilter(const vtkMeshMarkExtractFilter&) = delete;
  void operator=(const vtkMeshMarkExtractFilter&) = delete;
  std::string Bits, Payload;
  std::vector<double> Soft;
  bool DecodedOk = false;
  bool Compared = false, PayloadOk = false;
  double Ber = 0, Correlation = 0;
};
