// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkMethodFilter
 * @brief What every embed and extract stage shares: the key (a key file,
 * bytes, or MESHMARK_KEY), the error-correction switch and the method's
 * strength, resolved against the method's description
 * (method_description.h).
 */
#pragma once

#include <exception>

#include "MeshMarkCoreModule.h"
#include "vtkMeshMarkKeyedAlgorithm.h"

#include <string>

class MESHMARKCORE_EXPORT vtkMeshMarkMethodFilter : public vtkMeshMarkKeyedAlgorithm
{
public:
  vtkTypeMacro(vtkMeshMarkMethodFilter, vtkMeshMarkKeyedAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Error correction (CRC-16 + rate-1/2 convolutional code): the payload
  /// has N/2 - 22 bits. Default: off.
  vtkSetMacro(ErrorCorrection, bool);
  vtkGetMacro(ErrorCorrection, bool);
  vtkBooleanMacro(ErrorCorrection, bool);

  /// The method's strength (its meaning and domain: `meshmark methods`).
  /// Default: the method's default strength (0 also means it; for a
  /// private method's extraction, 0: the record's). A value outside the
  /// method's domain fails the run.
  vtkSetMacro(Strength, double);
  vtkGetMacro(Strength, double);
  /// The strength the last run used.
  vtkGetMacro(StrengthUsed, double);

  /// Why the last run failed: 0 (it did not, or a computation failed), 3
  /// (bad input: a key or record that cannot be read or trusted) or 4 (an
  /// output, the owner's record, could not be written). The command's exit
  /// codes.
  vtkGetMacro(FailureKind, int);

  /// Method name as the command line spells it ("cho-mean", ...): the
  /// key of its description (method_description.h).
  virtual const char* GetMethodName() = 0;

protected:
  vtkMeshMarkMethodFilter();
  int FailureKind = 0;
  /// The failure kind of an exception (InputError 3, OutputError 4, else 0).
  static int FailureKindOf(const std::exception& e);
  ~vtkMeshMarkMethodFilter() override;

  /// Sets Strength to the method's default strength (from a constructor,
  /// previous_method null), or, when the method changes (SetVariant), to
  /// the new method's default if it was the previous method's.
  void FollowDefaultStrength(const char* previous_method);
  /// Sets a method's Variant (clamped to [0, max_variant]), the strength
  /// following the new variant's default unless it was set.
  void ChangeVariant(int& variant, int value, int max_variant = 1);

  bool ErrorCorrection = false;
  double Strength = 0.0;
  double StrengthUsed = 0.0;

private:
  vtkMeshMarkMethodFilter(const vtkMeshMarkMethodFilter&) = delete;
  void operator=(const vtkMeshMarkMethodFilter&) = delete;
};
