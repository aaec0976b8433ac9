// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkGeodesicExtract
 * @brief Blind extraction of the geodesic watermark: moment frame, source,
 * fast marching, strips, strip statistics, then bits and soft values. Needs
 * only the key and N.
 *
 * Sign hypotheses: where the third-order moment along e1 or e2 is close to
 * zero (|skewness| < SignMargin), a small attack may have flipped that
 * axis; every such sign is then tried (up to four frames, each with its own
 * source) and the frame with the largest mean of min(|soft| / c, 1) is
 * kept, c the median |soft| over all frames tried (so the choice does not
 * depend on the Strength given). The output has StripId and
 * GeodesicDistance for the frame kept, and field data
 * GeodesicSignHypotheses (how many were tried).
 *
 * Variant ROBUST ("geodesic-robust", MeshMark's own): ProVar's strips,
 * read with the chosen frame's source refined by a compass search on the
 * surface that maximises the same confidence (SourceSearch readings at
 * most; geodesic_sync.h). The papers' variants read from the source found
 * (SourceSearch 0) unless told otherwise.
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkMeshMarkExtractFilter.h"

class MESHMARKGEODESIC_EXPORT vtkGeodesicExtract : public vtkMeshMarkExtractFilter
{
public:
  static vtkGeodesicExtract* New();
  vtkTypeMacro(vtkGeodesicExtract, vtkMeshMarkExtractFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum
  {
    MEAN = 0,
    VARIANCE = 1,
    ROBUST = 2
  };
  /// (The strength and SourceSearch follow the variant's defaults unless
  /// they were set.)
  void SetVariant(int variant);
  vtkGetMacro(Variant, int);
  vtkSetMacro(Trim, double);
  vtkGetMacro(Trim, double);
  /// Moment domain: 0 volume (default), 1 surface; as at embedding.
  vtkSetMacro(Domain, int);
  vtkGetMacro(Domain, int);
  /// |skewness| below which both signs of an axis are tried. Default 0.05;
  /// 0 trusts the sign rule always.
  vtkSetMacro(SignMargin, double);
  vtkGetMacro(SignMargin, double);
  /// Hypotheses tried in the last run.
  vtkGetMacro(SignHypotheses, int);
  /// Readings the source search may add (0: read from the source found).
  /// Default: 0, for ROBUST 16.
  vtkSetMacro(SourceSearch, int);
  vtkGetMacro(SourceSearch, int);
  /// Readings the search made in the last run, and how often it moved.
  vtkGetMacro(SourceReads, int);
  vtkGetMacro(SourceMoves, int);

  /// Strips of equal area (boundaries at area quantiles of the distance)
  /// instead of the paper's equal geodesic width; must match at
  /// extraction. Default: off.
  vtkSetMacro(EqualAreaStrips, bool);
  vtkGetMacro(EqualAreaStrips, bool);
  vtkBooleanMacro(EqualAreaStrips, bool);

  const char* GetMethodName() override;

protected:
  bool CheckProperties() override;
  vtkGeodesicExtract();
  ~vtkGeodesicExtract() override;
  ExtractOutput ExtractBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    std::size_t nbits) override;

private:
  vtkGeodesicExtract(const vtkGeodesicExtract&) = delete;
  void operator=(const vtkGeodesicExtract&) = delete;
  int Variant = 0;
  double Trim = 0.01;
  int Domain = 0;
  bool EqualAreaStrips = false;
  double SignMargin = 0.05;
  int SignHypotheses = 0;
  int SourceSearch = 0;
  int SourceReads = 0, SourceMoves = 0;
};
