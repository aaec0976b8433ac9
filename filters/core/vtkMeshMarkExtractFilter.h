// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkExtractFilter
 * @brief Base of every watermark extraction stage (blind; the private
 * methods' through vtkMeshMarkPrivateExtractFilter).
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
#include "vtkMeshMarkMethodFilter.h"

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

class vtkFieldData;
#ifndef __VTK_WRAP__
namespace meshmark
{
struct RegistrationReference;
}
#endif

class MESHMARKCORE_EXPORT vtkMeshMarkExtractFilter : public vtkMeshMarkMethodFilter
{
public:
  vtkTypeMacro(vtkMeshMarkExtractFilter, vtkMeshMarkMethodFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Number of raw embedded bits N. Default: 64 (a private method: 0, the
  /// owner's record's).
  vtkSetMacro(NumberOfBits, int);
  vtkGetMacro(NumberOfBits, int);

  /// The payload (hex) that was embedded, if known: the run then also
  /// measures the BER, the correlation and whether the payload read is it.
  /// Default: empty (nothing compared).
  vtkSetStdStringFromCharMacro(ExpectedPayloadHex);
  vtkGetCharFromStdStringMacro(ExpectedPayloadHex);

  /// The detection decision's false-alarm probability: Detected is
  /// PValue <= FalseAlarm. Default 1e-6 (filters/kernels/crypto/detection.h).
  vtkSetMacro(FalseAlarm, double);
  vtkGetMacro(FalseAlarm, double);

  /// Results, valid after Update.
  std::string GetBitsString() const { return this->Bits; }
  std::string GetPayloadHex() const { return this->Payload; }
  bool GetDecodedOk() const { return this->DecodedOk; }
  /// The payload read as text (meshmark::BitsToMessage: a payload embedded
  /// with a message), and whether it reads as one at all.
  bool GetHasMessage() const { return this->HasMessage; }
  std::string GetMessage() const { return this->Message; }
  /// The number of bits read (N).
  int GetNumberOfBitsRead() const { return static_cast<int>(this->Bits.size()); }
  /// With an expected payload: the raw bit error rate (against the payload,
  /// or its encoding with error correction), the correlation of the raw
  /// bits (+-1), and whether the payload read is the expected one.
  bool GetCompared() const { return this->Compared; }
  double GetBitErrorRate() const { return this->Ber; }
  double GetCorrelation() const { return this->Correlation; }
  bool GetPayloadOk() const { return this->PayloadOk; }
  /// The detection decision (filters/kernels/crypto/detection.h): the probability
  /// that a mesh without our mark agrees at least this well, the test used
  /// ("expected-payload", "error-correction", "none"), the raw bits that
  /// agree, and PValue <= FalseAlarm.
  double GetPValue() const { return this->PValue; }
  bool GetDetected() const { return this->Detected; }
  std::string GetDetectionTest() const { return this->DetectionTest; }
  int GetAgreeingBits() const { return this->AgreeingBits; }
  /// A private method's registration of the suspect onto the original's
  /// pose (registration.h): whether the last run registered it, the RMS
  /// distance of the reference points as a fraction of the diagonal, the
  /// fraction of them on the suspect's surface, and the similarity's scale.
  /// Also field data of the output (RegistrationResidualPercent,
  /// RegistrationInlierFraction, RegistrationScale, RegistrationMatrix).
  bool GetRegistered() const { return this->Registered; }
  double GetRegistrationResidual() const { return this->RegistrationResidual; }
  double GetRegistrationInliers() const { return this->RegistrationInliers; }
  double GetRegistrationScale() const { return this->RegistrationScale; }
#ifndef __VTK_WRAP__
  /// The similarity (suspect to original, row-major 4x4).
  const std::array<double, 16>& GetRegistrationMatrix() const
  {
    return this->RegistrationMatrix;
  }
  /// The soft values of the chosen reading, de-whitened (one per raw bit;
  /// empty before a successful run).
  const std::vector<double>& GetSoft() const
  {
    static const std::vector<double> none;
    return this->SoftReadings.empty() ? none : this->SoftReadings.front();
  }
  /// The soft values of every reading the method tried, de-whitened like
  /// GetSoft: the chosen one first (GetSoft), then the others (the
  /// geodesic methods' frame sign hypotheses; one entry for the others). A
  /// trace tests a codeword against each, a hypothesis more per reading.
  const std::vector<std::vector<double>>& GetSoftReadings() const
  {
    return this->SoftReadings;
  }
  /// A method's further results of the last run (how much of the record
  /// met the suspect: regions, patches, samples), each published as a
  /// one-value field data array of the output (`field`) and in the
  /// registration of `extract --json` (`json`; an integer when `integer`).
  struct ExtraResult
  {
    std::string field, json;
    double value = 0;
    bool integer = false;
  };
  virtual std::vector<ExtraResult> GetExtraResults() const
  {
    return {};
  }
#endif

protected:
  vtkMeshMarkExtractFilter();
  ~vtkMeshMarkExtractFilter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Checks the properties against the method's description before
  /// anything runs (method_domains.h): false after an error naming the
  /// domain. A method's class adds its own properties to the base's.
  virtual bool CheckProperties();

  struct ExtractOutput
  {
    std::vector<double> soft; // one per bit, > 0 means the embedded bit was 1
    // The other readings the method tried and did not choose (the same
    // size as soft each), for a trace: see GetSoftReadings.
    std::vector<std::vector<double>> alternatives;
    std::vector<int> vertex_bin;
    // Name of the vertex_bin array ("BinId" unless the method says), and
    // further per-vertex diagnostic arrays (name, one value per vertex).
    std::string region_array;
    std::vector<std::pair<std::string, std::vector<double>>> extra_arrays;
    // Per-face diagnostic arrays (name, one value per face).
    std::vector<std::pair<std::string, std::vector<int>>> cell_arrays; // id arrays
  };
#ifndef __VTK_WRAP__
  /// For a private method's ExtractBits: registers the suspect onto the
  /// owner's record's reference, keeps the result for the getters and the
  /// field data, and returns the suspect's points in the original's pose.
  std::vector<double> RegisterSuspect(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    const meshmark::RegistrationReference& reference);
#endif
  virtual ExtractOutput ExtractBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    std::size_t nbits) = 0;

  int NumberOfBits = 64;
  std::string ExpectedPayloadHex;
  double FalseAlarm = 1e-6;

private:
  vtkMeshMarkExtractFilter(const vtkMeshMarkExtractFilter&) = delete;
  void operator=(const vtkMeshMarkExtractFilter&) = delete;
  std::string Bits, Payload, Message;
  bool HasMessage = false;
  std::vector<std::vector<double>> SoftReadings; // the chosen reading first
  bool DecodedOk = false;
  bool Compared = false, PayloadOk = false;
  double Ber = 0, Correlation = 0;
  double PValue = 1;
  bool Detected = false;
  std::string DetectionTest = "none";
  int AgreeingBits = 0;
  bool Registered = false;
  double RegistrationResidual = 0, RegistrationInliers = 0, RegistrationScale = 1;
  std::array<double, 16> RegistrationMatrix{};
};
