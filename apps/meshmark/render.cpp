// SPDX-License-Identifier: GPL-3.0-or-later
#include "render.h"

#include "cli_support.h"
#include "description/param_description.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"
#include "geometry/registration.h"
#include "mesh/array_names.h"
#include "polydata_access.h"

#include "vtkActor.h"
#include "vtkActor2D.h"
#include "vtkAxisActor2D.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCoordinate.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkLookupTable.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkPolyDataNormals.h"
#include "vtkProperty.h"
#include "vtkProperty2D.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkScalarBarActor.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkSurfaceDistance.h"
#include "vtkTextActor.h"
#include "vtkTextProperty.h"
#include "vtkTubeFilter.h"
#include "vtkUnsignedCharArray.h"
#include "vtkWindowToImageFilter.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>

namespace meshmark
{
namespace
{
// Caps no picture a person makes reaches: 8K UHD is 33.2 million pixels
// (a render takes about 40 bytes a pixel); a chart of more bars than this
// is unreadable, and an extract --json of the largest payload is far below
// the file cap.
constexpr long long kMaxRenderPixels = 36000000;
constexpr std::size_t kMaxRenderedBits = 65536;
constexpr std::uint64_t kMaxExtractJsonBytes = std::uint64_t(16) << 20;
} // namespace

// The colour maps' definition, compiled in (colour_maps.cpp.in).
extern const char* const kColourMapsJson;

namespace
{
// The colour maps (paraview/views/colour_maps.json, compiled in).
const nlohmann::json& ColourMaps()
{
  static const nlohmann::json maps = nlohmann::json::parse(kColourMapsJson);
  return maps;
}
std::array<double, 3> ColourOf(const nlohmann::json& rgb)
{
  return { rgb.at(0).get<double>(), rgb.at(1).get<double>(), rgb.at(2).get<double>() };
}
// The categorical palette's k-th colour (cycling), the colour of no region,
// of text.
std::array<double, 3> Categorical(std::size_t k)
{
  const auto& c = ColourMaps().at("categorical").at("colours");
  return ColourOf(c.at(k % c.size()));
}
std::array<double, 3> NoRegion()
{
  return ColourOf(ColourMaps().at("none"));
}
// 256 colours of map `which` ("sequential", "ordered", "diverging") over
// [lo, hi].
void FillMap(vtkLookupTable* lut, const char* which, double lo, double hi)
{
  const auto& pts = ColourMaps().at(which).at("points");
  const int n = 256;
  lut->SetNumberOfTableValues(n);
  lut->SetRange(lo, hi > lo ? hi : lo + 1e-12);
  for (int i = 0; i < n; ++i)
  {
    const double x = static_cast<double>(i) / (n - 1);
    std::size_t k = 1;
    while (k + 1 < pts.size() && pts[k].at(0).get<double>() < x)
      ++k;
    const double x0 = pts[k - 1].at(0).get<double>(), x1 = pts[k].at(0).get<double>();
    const double t = x1 > x0 ? std::clamp((x - x0) / (x1 - x0), 0.0, 1.0) : 0.0;
    double rgb[3];
    for (int c = 0; c < 3; ++c)
      rgb[c] = (1 - t) * pts[k - 1].at(c + 1).get<double>() + t * pts[k].at(c + 1).get<double>();
    lut->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1);
  }
}

// A colour for each region (id >= 0) so that regions sharing a vertex
// never share a colour: a greedy colouring of the regions' adjacency graph,
// the most connected first. `cells`: the ids are the cells' (else the
// points').
std::map<long long, std::size_t> ColourRegions(vtkPolyData* mesh, vtkDataArray* ids, bool cells)
{
  std::map<long long, std::set<long long>> neighbours;
  std::map<vtkIdType, std::set<long long>> byPoint;
  vtkNew<vtkIdList> pts;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    mesh->GetCellPoints(c, pts);
    std::set<long long> seen;
    if (cells)
    {
      const long long r = static_cast<long long>(ids->GetTuple1(c));
      if (r >= 0)
        for (vtkIdType k = 0; k < pts->GetNumberOfIds(); ++k)
          byPoint[pts->GetId(k)].insert(r);
      if (r >= 0)
        seen.insert(r);
    }
    else
      for (vtkIdType k = 0; k < pts->GetNumberOfIds(); ++k)
      {
        const long long r = static_cast<long long>(ids->GetTuple1(pts->GetId(k)));
        if (r >= 0)
          seen.insert(r);
      }
    for (long long r : seen)
      neighbours[r].insert(seen.begin(), seen.end());
  }
  for (const auto& [p, touching] : byPoint)
    for (long long r : touching)
      neighbours[r].insert(touching.begin(), touching.end());
  std::vector<long long> order;
  for (auto& [r, n] : neighbours)
  {
    n.erase(r);
    order.push_back(r);
  }
  std::stable_sort(order.begin(),
    order.end(),
    [&](long long a, long long b) { return neighbours[a].size() > neighbours[b].size(); });
  std::map<long long, std::size_t> colour;
  for (long long r : order)
  {
    std::set<std::size_t> used;
    for (long long q : neighbours[r])
      if (colour.count(q))
        used.insert(colour[q]);
    std::size_t k = 0;
    while (used.count(k))
      ++k;
    colour[r] = k;
  }
  return colour;
}

vtkSmartPointer<vtkPolyData> Read(const std::string& file, bool sanitize)
{
  vtkNew<vtkMeshMarkReader> r;
  r->SetFileName(file.c_str());
  r->SetRequireFaces(sanitize);
  vtkNew<vtkMeshMarkErrorObserver> errors;
  errors->Watch(r);
  vtkNew<vtkMeshSanitize> s;
  s->SetInputConnection(r->GetOutputPort());
  errors->Watch(s);
  if (sanitize)
    s->Update();
  else
    r->Update();
  if (errors->HasError())
    throw CliError(kExitInput, errors->GetErrors().front());
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->ShallowCopy(sanitize ? s->GetOutputDataObject(0) : r->GetOutputDataObject(0));
  return pd;
}

std::string Short(double v)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double Percentile(std::vector<double> v, double q)
{
  if (v.empty())
    return 0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// A title in the upper left corner; its font grows with the picture (a size
// given for 480 rows).
void AddTitle(vtkRenderer* ren, const std::string& text, int height, int size = 20)
{
  const double scale = std::max(1.0, height / 480.0);
  vtkNew<vtkTextActor> t;
  t->SetInput(text.c_str());
  t->GetTextProperty()->SetFontSize(static_cast<int>(size * scale));
  t->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  t->GetTextProperty()->SetVerticalJustificationToTop();
  t->SetDisplayPosition(static_cast<int>(12 * scale), height - static_cast<int>(12 * scale));
  ren->AddActor2D(t);
}

// The picture, written atomically as PNG.
void Save(vtkRenderWindow* win, const std::string& path)
{
  win->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(win);
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> png;
  png->SetInputConnection(grab->GetOutputPort());
  png->WriteToMemoryOn();
  png->Write();
  vtkUnsignedCharArray* bytes = png->GetResult();
  if (!bytes || bytes->GetNumberOfValues() == 0)
    throw CliError(kExitFailure, "the picture could not be encoded");
  try
  {
    WriteFileAtomically(path,
      std::string(reinterpret_cast<const char*>(bytes->GetPointer(0)),
        static_cast<std::size_t>(bytes->GetNumberOfValues())));
  }
  catch (const std::runtime_error& e)
  {
    throw CliError(kExitOutput, e.what());
  }
}

vtkSmartPointer<vtkRenderWindow> Window(const RenderOptions& o, vtkRenderer* ren)
{
  auto win = vtkSmartPointer<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetSize(o.width, o.height);
  win->SetMultiSamples(0);
  ren->SetBackground(1, 1, 1);
  win->AddRenderer(ren);
  return win;
}

// Frames a mesh in the part of the picture the text leaves free (x0..x1,
// y0..y1 in fractions of the width and height): the projection of its
// points (its silhouette's extent, under the perspective) fills that box as
// far as it can and is centred in it.
void Frame(vtkRenderer* ren,
  vtkPolyData* mesh,
  double aspect,
  double x0,
  double x1,
  double y0,
  double y1)
{
  vtkCamera* cam = ren->GetActiveCamera();
  vtkPoints* pts = mesh->GetPoints();
  if (!pts || pts->GetNumberOfPoints() == 0)
    return;
  const vtkIdType n = pts->GetNumberOfPoints();
  const vtkIdType stride = std::max<vtkIdType>(1, n / 20000);
  for (int pass = 0; pass < 4; ++pass)
  {
    ren->ResetCameraClippingRange();
    vtkMatrix4x4* m = cam->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
    double e[4] = { HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL };
    for (vtkIdType i = 0; i < n; i += stride)
    {
      double p[4] = { 0, 0, 0, 1 }, q[4];
      pts->GetPoint(i, p);
      m->MultiplyPoint(p, q);
      if (!(q[3] > 0))
        continue;
      const double x = (q[0] / q[3] + 1) / 2, y = (q[1] / q[3] + 1) / 2;
      e[0] = std::min(e[0], x);
      e[1] = std::max(e[1], x);
      e[2] = std::min(e[2], y);
      e[3] = std::max(e[3], y);
    }
    const double w = e[1] - e[0], h = e[3] - e[2];
    if (!(w > 0 && h > 0))
      return;
    // Centre: the offset of the projection's centre from the box's, in
    // degrees of the view angle.
    const double angle = cam->GetViewAngle();
    const double dx = ((e[0] + e[1]) / 2 - (x0 + x1) / 2) * angle * aspect;
    const double dy = ((e[2] + e[3]) / 2 - (y0 + y1) / 2) * angle;
    // A pan (the camera and its focal point moved together in the view
    // plane) by that many degrees at the focal distance; then the zoom.
    double f[3], p[3], up[3], dir[3], right[3];
    cam->GetFocalPoint(f);
    cam->GetPosition(p);
    cam->GetViewUp(up);
    for (int k = 0; k < 3; ++k)
      dir[k] = f[k] - p[k];
    const double dist = vtkMath::Norm(dir);
    vtkMath::Normalize(dir);
    vtkMath::Cross(dir, up, right);
    vtkMath::Normalize(right);
    vtkMath::Cross(right, dir, up);
    const double perDegree = dist * std::tan(vtkMath::RadiansFromDegrees(1.0));
    for (int k = 0; k < 3; ++k)
    {
      const double shift = (dx * right[k] + dy * up[k]) * perDegree;
      f[k] += shift;
      p[k] += shift;
    }
    cam->SetFocalPoint(f);
    cam->SetPosition(p);
    cam->Zoom(std::min((x1 - x0) / w, (y1 - y0) / h));
  }
  ren->ResetCameraClippingRange();
}

// How many labels the bit axis has: integer steps that divide N - 1, at
// most 10 labels (2 when no such step: 0 and N - 1).
int BitTicks(std::size_t n)
{
  if (n < 2)
    return 2;
  for (std::size_t labels = std::min<std::size_t>(10, n); labels > 2; --labels)
    if ((n - 1) % (labels - 1) == 0)
      return static_cast<int>(labels);
  return 2;
}

// The soft value of every bit, one bar each: positive reads 1, negative 0,
// +-1 the embedded strength.
int RenderSoftValues(const RenderOptions& o)
{
  std::string text;
  try
  {
    text = ReadFileBytes(o.extract_json, kMaxExtractJsonBytes);
  }
  catch (const InputError& e)
  {
    throw CliError(kExitInput, e.what());
  }
  std::string why;
  const nlohmann::json j = ParseJsonBounded(text, kMaxJsonDepth, &why);
  if (j.is_discarded())
    throw CliError(kExitInput, o.extract_json + ": not the JSON of extract --json (" + why + ")");
  if (!j.is_object() || !j.contains("soft") || !j["soft"].is_array() || j["soft"].empty())
    throw CliError(
      kExitInput, o.extract_json + ": no \"soft\" values (extract --json writes them)");
  if (j["soft"].size() > kMaxRenderedBits)
    throw CliError(kExitUsage,
      o.extract_json + ": " + std::to_string(j["soft"].size()) +
        " soft values; a chart shows at most " + std::to_string(kMaxRenderedBits));
  std::vector<double> soft;
  for (const auto& v : j["soft"])
  {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw CliError(kExitInput, o.extract_json + ": a soft value is not a finite number");
    soft.push_back(v.get<double>());
  }
  // The bits that read wrong, when the payload embedded is known and the
  // bits are the payload's (no error correction): each hex digit four bits,
  // the most significant first, as extract --json writes "bits".
  std::vector<std::size_t> wrong;
  if (j.contains("expected_payload") && j["expected_payload"].is_string() && j.contains("bits") &&
      j["bits"].is_string() && !j.value("ecc", false))
  {
    const std::string hex = j["expected_payload"].get<std::string>();
    const std::string read = j["bits"].get<std::string>();
    std::string want;
    for (char h : hex)
    {
      const int v = std::isdigit(static_cast<unsigned char>(h))
                      ? h - '0'
                      : (std::tolower(static_cast<unsigned char>(h)) >= 'a' &&
                              std::tolower(static_cast<unsigned char>(h)) <= 'f'
                            ? std::tolower(static_cast<unsigned char>(h)) - 'a' + 10
                            : -1);
      if (v < 0)
      {
        want.clear();
        break;
      }
      for (int b = 3; b >= 0; --b)
        want += ((v >> b) & 1) ? '1' : '0';
    }
    if (want.size() >= read.size() && read.size() == soft.size())
      for (std::size_t i = 0; i < read.size(); ++i)
        if (read[i] != want[i])
          wrong.push_back(i);
  }
  const double top = std::max(1.5,
    std::min(4.0,
      Percentile(
        [&]
        {
          std::vector<double> a;
          for (double s : soft)
            a.push_back(std::fabs(s));
          return a;
        }(),
        0.98) *
        1.1));
  // The range on round ticks: steps of 0.5 up to 2, else of 1.
  const double step = top <= 2 ? 0.5 : 1.0;
  const double range = std::ceil(top / step - 1e-9) * step;
  const int ticks = static_cast<int>(std::lround(2 * range / step)) + 1;
  const double n = static_cast<double>(soft.size());
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> quads;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  auto quad = [&](double x0, double x1, double y0, double y1, const unsigned char rgb[3])
  {
    const vtkIdType b = pts->GetNumberOfPoints();
    pts->InsertNextPoint(x0, y0, 0);
    pts->InsertNextPoint(x1, y0, 0);
    pts->InsertNextPoint(x1, y1, 0);
    pts->InsertNextPoint(x0, y1, 0);
    const vtkIdType ids[4] = { b, b + 1, b + 2, b + 3 };
    quads->InsertNextCell(4, ids);
    colours->InsertNextTypedTuple(rgb);
  };
  const unsigned char one[3] = { 31, 119, 180 }, zero[3] = { 255, 127, 14 },
                      grey[3] = { 90, 90, 90 }, light[3] = { 200, 200, 200 };
  for (std::size_t i = 0; i < soft.size(); ++i)
  {
    const double s = std::clamp(soft[i], -range, range);
    quad(static_cast<double>(i) + 0.1,
      static_cast<double>(i) + 0.9,
      std::min(0.0, s),
      std::max(0.0, s),
      s > 0 ? one : zero);
  }
  const unsigned char red[3] = { 214, 39, 40 };
  for (std::size_t i : wrong) // a red mark under each bit that reads wrong
    quad(static_cast<double>(i) + 0.05,
      static_cast<double>(i) + 0.95,
      -range * 1.1,
      -range * 1.03,
      red);
  quad(0, n, -0.004 * range, 0.004 * range, grey); // the axis
  for (double y : { -1.0, 1.0 })
    quad(0, n, y - 0.01 * range, y + 0.01 * range, light); // the embedded strength
  vtkNew<vtkPolyData> bars;
  bars->SetPoints(pts);
  bars->SetPolys(quads);
  bars->GetCellData()->SetScalars(colours);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(bars);
  mapper->SetColorModeToDirectScalars();
  mapper->SetScalarModeToUseCellData();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();
  // The view: the bars' [-range, range] over the middle of the picture
  // (a title above, the red marks and the bit axis below), their N bars
  // over 80 % of its width whatever N.
  const double aspect = static_cast<double>(o.width) / o.height;
  const double viewScale = range * 1.667;
  actor->SetScale(0.8 * 2 * viewScale * aspect / n, 1, 1);
  vtkNew<vtkRenderer> ren;
  ren->AddActor(actor);
  auto win = Window(o, ren);
  ren->ResetCamera();
  ren->GetActiveCamera()->ParallelProjectionOn();
  ren->GetActiveCamera()->SetParallelScale(viewScale);
  {
    // Centred on the value 0 (the red marks below would shift the bounds').
    double f[3], p[3];
    ren->GetActiveCamera()->GetFocalPoint(f);
    ren->GetActiveCamera()->GetPosition(p);
    ren->GetActiveCamera()->SetFocalPoint(f[0], 0, f[2]);
    ren->GetActiveCamera()->SetPosition(p[0], 0, p[2]);
  }
  // Axes with tick values: the soft value on the left (the bars span
  // [-top, top] of the view's +-1.15 top), the bit index below.
  const double scale = std::max(1.0, o.height / 480.0);
  const double half = range / (2 * viewScale), left = 0.1, right = 0.9;
  auto axis = [&](double x0,
                double y0,
                double x1,
                double y1,
                double lo,
                double hi,
                int labels,
                const char* name,
                bool vertical)
  {
    vtkNew<vtkAxisActor2D> a;
    a->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    a->GetPosition2Coordinate()->SetCoordinateSystemToNormalizedViewport();
    a->GetPositionCoordinate()->SetValue(x0, y0);
    a->GetPosition2Coordinate()->SetValue(x1, y1);
    a->SetRange(lo, hi);
    a->SetNumberOfLabels(labels);
    a->SetLabelFormat("%.3g");
    a->SetTitle(name);
    a->AdjustLabelsOff();
    a->SetFontFactor(1.0);
    a->SetLabelFactor(1.0);
    a->SizeFontRelativeToAxisOff();
    a->GetProperty()->SetColor(0.1, 0.1, 0.1);
    for (vtkTextProperty* t : { a->GetLabelTextProperty(), a->GetTitleTextProperty() })
    {
      t->SetColor(0.1, 0.1, 0.1);
      t->SetFontSize(static_cast<int>(13 * scale));
      t->ItalicOff();
      t->BoldOff();
      t->ShadowOff();
    }
    (void)vertical;
    ren->AddActor2D(a);
  };
  // VTK draws a vertical axis's ticks to the right of its direction: from
  // the top down, they point left, away from the bars.
  axis(left - 0.01, 0.5 + half, left - 0.01, 0.5 - half, range, -range, ticks, "", true);
  axis(left,
    0.5 - half * 1.16,
    right,
    0.5 - half * 1.16,
    0,
    n - 1,
    BitTicks(soft.size()),
    "bit index",
    false);
  std::string title = o.title;
  if (title.empty())
  {
    title = "Soft value of each of " + std::to_string(soft.size()) + " bits (" +
            j.value("method", std::string("?")) +
            ")\nblue reads 1, orange 0; grey lines at +-1, the embedded strength";
    if (j.contains("ber"))
      title += "; BER " + Short(j["ber"].get<double>());
    if (!wrong.empty())
      title += "\nred marks: the " + std::to_string(wrong.size()) + " bits that read wrong";
  }
  AddTitle(ren, title, o.height, 18);
  Save(win, o.output);
  return kExitOk;
}

struct Colouring
{
  vtkSmartPointer<vtkDataArray> values;
  bool cells = false;
  std::string name, unit;
  std::string note; // a line of the title after the name and unit ("" none)
};

// Ids whose order means something (iso-geodesic strips along the distance,
// Cho's vertex-norm bins along the norm): drawn on a sequential map with a
// colour bar; other ids are unordered regions (no colour bar).
bool OrderedIds(const Colouring& c)
{
  return c.name == names::StripId || (c.name == names::BinId && !c.cells);
}

// A copy not in its reference's pose (an attacked copy: turned, moved,
// scaled) shows the rigid offset, not the mark: it is registered onto the
// reference first (its points moved into the reference's pose), or refused
// when it does not register. In pose: centres within 0.5 % of the
// reference's diagonal and diagonals within 0.5 % of each other. Returns a
// note for the title ("" when the copy was in pose).
std::string IntoReferencePose(vtkPolyData* mesh, vtkPolyData* ref, const std::string& reference)
{
  auto frame = [](vtkPolyData* pd, double centre[3])
  {
    double b[6];
    pd->GetBounds(b);
    for (int k = 0; k < 3; ++k)
      centre[k] = (b[2 * k] + b[2 * k + 1]) / 2;
    return std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                     (b[5] - b[4]) * (b[5] - b[4]));
  };
  double cm[3], cr[3];
  const double dm = frame(mesh, cm), dr = frame(ref, cr);
  if (!(dr > 0))
    throw CliError(kExitInput, reference + ": a reference without extent");
  const double offset = std::sqrt(vtkMath::Distance2BetweenPoints(cm, cr)) / dr;
  if (offset < 0.005 && std::fabs(dm / dr - 1) < 0.005)
    return "";
  TriMesh copy, original;
  vtkNew<vtkMeshSanitize> clean;
  clean->SetInputData(mesh);
  clean->Update();
  if (!TrianglesFromPolyData(vtkPolyData::SafeDownCast(clean->GetOutputDataObject(0)), copy)
         .empty() ||
      !TrianglesFromPolyData(ref, original).empty())
    throw CliError(kExitInput, "--reference: the copy or the reference is no triangle mesh");
  RegistrationResult r;
  try
  {
    r = RegisterToReference(copy.view(), MakeRegistrationReference(original.view(), 2048));
  }
  catch (const std::exception& e)
  {
    throw CliError(kExitInput,
      "--reference: the copy is not in the reference's pose (its centre " + Short(100 * offset) +
        " % of the diagonal away) and cannot be registered onto it (" + e.what() +
        "): render it without --reference");
  }
  if (!(r.residual < 0.01) || !(r.inlier_fraction > 0.5))
    throw CliError(kExitInput,
      "--reference: the copy is not in the reference's pose (its centre " + Short(100 * offset) +
        " % of the diagonal away) and does not register onto it (residual " +
        Short(100 * r.residual) + " % of the diagonal, " + Short(100 * r.inlier_fraction) +
        " % inliers): is it a copy of " + reference + "? Render it without --reference");
  vtkNew<vtkPoints> moved;
  moved->SetDataTypeToDouble();
  moved->SetNumberOfPoints(mesh->GetNumberOfPoints());
  const auto& m = r.matrix;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3];
    mesh->GetPoint(i, p);
    moved->SetPoint(i,
      m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3],
      m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7],
      m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11]);
  }
  mesh->SetPoints(moved);
  return "\nregistered onto it first (residual " + Short(100 * r.residual) + " % of the diagonal)";
}

// The array to colour by: one the file has, or the displacement from the
// reference computed here (per vertex when the vertices correspond, else
// the distance to the reference's surface), after registering a copy that
// is not in the reference's pose.
Colouring ChooseColouring(const RenderOptions& o, vtkPolyData* mesh)
{
  Colouring c;
  if (!o.reference.empty())
  {
    // The reference read once as a clean triangle mesh (registration, the
    // distance to its surface) and once as the file is (its vertices, for
    // a copy whose vertices correspond).
    vtkSmartPointer<vtkPolyData> clean = Read(o.reference, true);
    const std::string registered = IntoReferencePose(mesh, clean, o.reference);
    vtkSmartPointer<vtkPolyData> ref = Read(o.reference, false);
    double b[6];
    ref->GetBounds(b);
    const double diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                                  (b[5] - b[4]) * (b[5] - b[4]));
    auto d = vtkSmartPointer<vtkDoubleArray>::New();
    d->SetName("Displacement");
    if (ref->GetNumberOfPoints() == mesh->GetNumberOfPoints() && diag > 0)
    {
      d->SetNumberOfValues(mesh->GetNumberOfPoints());
      for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
      {
        double p[3], q[3];
        mesh->GetPoint(i, p);
        ref->GetPoint(i, q);
        d->SetValue(i,
          100 *
            std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                      (p[2] - q[2]) * (p[2] - q[2])) /
            diag);
      }
      c.name = "vertex displacement from " + o.reference.substr(o.reference.find_last_of('/') + 1) +
               registered;
    }
    else
    {
      vtkNew<vtkSurfaceDistance> sd;
      sd->SetReferenceData(clean);
      sd->SetDistortedData(mesh);
      sd->SetNumberOfSamples(100000);
      sd->Update();
      auto* out = vtkPolyData::SafeDownCast(sd->GetOutputDataObject(0));
      vtkDataArray* a = out ? out->GetPointData()->GetArray(names::SurfaceDistance) : nullptr;
      if (!a || a->GetNumberOfTuples() != mesh->GetNumberOfPoints())
        throw CliError(kExitFailure, "the distance to the reference could not be computed");
      // SurfaceDistance is in model units: in % of the reference's diagonal.
      d->SetNumberOfValues(a->GetNumberOfTuples());
      for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
        d->SetValue(i, diag > 0 ? 100 * a->GetTuple1(i) / diag : 0.0);
      c.name =
        "distance to the surface of " + o.reference.substr(o.reference.find_last_of('/') + 1);
    }
    c.values = d;
    c.unit = "% of the bounding-box diagonal";
    c.note = registered;
    return c;
  }
  std::vector<std::string> tries;
  if (!o.array.empty())
    tries = { o.array };
  else
    tries = { names::DisplacementMagnitude, names::StripId, names::BinId, names::GeodesicDistance };
  for (const auto& n : tries)
  {
    if (vtkDataArray* a = mesh->GetPointData()->GetArray(n.c_str()))
      return { a, false, n, "" };
    if (vtkDataArray* a = mesh->GetCellData()->GetArray(n.c_str()))
      return { a, true, n, "" };
  }
  if (!o.array.empty())
  {
    std::string have;
    for (auto* fd : { static_cast<vtkFieldData*>(mesh->GetPointData()),
           static_cast<vtkFieldData*>(mesh->GetCellData()) })
      for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
        if (fd->GetArrayName(i))
          have += std::string(have.empty() ? "" : ", ") + fd->GetArrayName(i);
    throw CliError(kExitUsage,
      o.input + " has no point or cell array '" + o.array +
        "' (it has: " + (have.empty() ? "none" : have) + ")");
  }
  return c;
}

bool IsId(vtkDataArray* a, const std::string& name)
{
  const int t = a->GetDataType();
  const bool integral = t != VTK_FLOAT && t != VTK_DOUBLE;
  return integral || (name.size() > 2 && name.compare(name.size() - 2, 2, "Id") == 0);
}

// The normal bins' orientation histogram (normal-binning's port 1): an
// arrow per bin along its centre, as long as the bin's area; the bins that
// carry bits in colour, the others grey, on a translucent unit sphere.
int RenderHistogram(const RenderOptions& o, vtkPolyData* h)
{
  vtkDataArray* area = h->GetPointData()->GetArray(names::BinArea);
  vtkDataArray* order = h->GetPointData()->GetArray(names::BinSelectedOrder);
  double longest = 0;
  for (vtkIdType i = 0; i < area->GetNumberOfTuples(); ++i)
    longest = std::max(longest, vtkMath::Norm(area->GetTuple3(i)));
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  int marked = 0;
  for (vtkIdType i = 0; i < h->GetNumberOfPoints(); ++i)
  {
    double p[3], v[3];
    h->GetPoint(i, p);
    area->GetTuple(i, v);
    const double s = longest > 0 ? 0.9 / longest : 0;
    const vtkIdType a = pts->InsertNextPoint(p);
    const vtkIdType b = pts->InsertNextPoint(p[0] + s * v[0], p[1] + s * v[1], p[2] + s * v[2]);
    const vtkIdType ids[2] = { a, b };
    lines->InsertNextCell(2, ids);
    const int bit = order ? static_cast<int>(order->GetTuple1(i)) : -1;
    unsigned char rgb[3] = { 150, 150, 150 };
    if (bit >= 0)
    {
      const auto c = Categorical(3); // marked bins in red
      for (int k = 0; k < 3; ++k)
        rgb[k] = static_cast<unsigned char>(255 * c[k]);
      ++marked;
    }
    colours->InsertNextTypedTuple(rgb);
  }
  vtkNew<vtkPolyData> arrows;
  arrows->SetPoints(pts);
  arrows->SetLines(lines);
  arrows->GetCellData()->SetScalars(colours);
  vtkNew<vtkTubeFilter> tubes;
  tubes->SetInputData(arrows);
  tubes->SetRadius(0.02);
  tubes->SetNumberOfSides(10);
  tubes->CappingOn();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(tubes->GetOutputPort());
  mapper->SetColorModeToDirectScalars();
  mapper->SetScalarModeToUseCellData();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(0.98);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(24);
  vtkNew<vtkPolyDataMapper> sm;
  sm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> sa;
  sa->SetMapper(sm);
  sa->GetProperty()->SetColor(0.9, 0.9, 0.95);
  sa->GetProperty()->SetOpacity(0.35);
  vtkNew<vtkRenderer> ren;
  ren->AddActor(actor);
  ren->AddActor(sa);
  auto win = Window(o, ren);
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(30);
  ren->GetActiveCamera()->Elevation(25);
  ren->ResetCamera();
  ren->GetActiveCamera()->Zoom(1.5);
  AddTitle(ren,
    o.title.empty() ? "orientation histogram: " + std::to_string(h->GetNumberOfPoints()) +
                        " bins of normals, arrows as long as their area\n" +
                        std::to_string(marked) + " bins carry bits (red), the others grey"
                    : o.title,
    o.height,
    18);
  Save(win, o.output);
  return kExitOk;
}

int RenderMesh(const RenderOptions& o)
{
  vtkSmartPointer<vtkPolyData> mesh = Read(o.input, false);
  if (mesh->GetNumberOfPolys() == 0 && o.array.empty() && o.reference.empty())
  {
    vtkDataArray* area = mesh->GetPointData()->GetArray(names::BinArea);
    if (area && area->GetNumberOfComponents() == 3)
      return RenderHistogram(o, mesh);
  }
  if (mesh->GetNumberOfPolys() + mesh->GetNumberOfStrips() == 0)
    throw CliError(kExitInput,
      o.input + ": no polygonal faces to render (" + std::to_string(mesh->GetNumberOfPoints()) +
        " points; an orientation histogram has a BinArea array)");
  Colouring c = ChooseColouring(o, mesh);
  vtkNew<vtkPolyDataNormals> normals; // smooth shading, arrays kept
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->ConsistencyOn();
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkRenderer> ren;
  vtkNew<vtkLookupTable> lut;
  std::string title = o.title;
  bool showBar = false; // a colour bar at the right (the mesh framed left of it)
  if (c.values && c.values->GetNumberOfComponents() == 1)
  {
    if (c.cells)
      mesh->GetCellData()->SetScalars(c.values);
    else
      mesh->GetPointData()->SetScalars(c.values);
    normals->Update();
    mapper->SetInputConnection(normals->GetOutputPort());
    // By name: the file's active scalars may be another array.
    if (c.cells)
      mapper->SetScalarModeToUseCellFieldData();
    else
      mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(c.values->GetName());
    mapper->ScalarVisibilityOn();
    std::vector<double> v(static_cast<std::size_t>(c.values->GetNumberOfTuples()));
    for (vtkIdType i = 0; i < c.values->GetNumberOfTuples(); ++i)
      v[static_cast<std::size_t>(i)] = c.values->GetTuple1(i);
    vtkNew<vtkScalarBarActor> bar;
    // Fonts and bars as large relative to the picture at any --size.
    const double scale = std::max(1.0, o.height / 480.0);
    showBar = true;
    const auto none = NoRegion();
    if (IsId(c.values, c.name) && OrderedIds(c))
    {
      // Ordered ids (iso-geodesic strips, Cho's vertex-norm bins): a
      // sequential map; -1 (none) grey.
      const double top = *std::max_element(v.begin(), v.end());
      FillMap(lut, "ordered", 0.0, std::max(top, 1.0));
      lut->SetBelowRangeColor(none[0], none[1], none[2], 1);
      lut->UseBelowRangeColorOn();
      if (title.empty())
        title = c.name + ": " + std::to_string(static_cast<long long>(top) + 1) +
                " ordered regions (" + ColourMaps().at("ordered").at("name").get<std::string>() +
                "; grey: none)";
      bar->SetNumberOfLabels(5);
      bar->SetLabelFormat("%.0f");
    }
    else if (IsId(c.values, c.name))
    {
      // Unordered regions: a colouring of their adjacency graph, so that
      // neighbouring regions never share a colour; -1 (none) grey.
      const auto colour = ColourRegions(mesh, c.values, c.cells);
      std::set<long long> ids;
      for (double x : v)
        ids.insert(static_cast<long long>(x));
      lut->IndexedLookupOn();
      lut->SetNumberOfTableValues(static_cast<vtkIdType>(ids.size()));
      vtkIdType k = 0;
      std::size_t used = 0;
      for (long long id : ids)
      {
        lut->SetAnnotation(vtkVariant(id), std::to_string(id));
        const auto it = colour.find(id);
        const auto rgb = id < 0 || it == colour.end() ? none : Categorical(it->second);
        if (it != colour.end())
          used = std::max(used, it->second + 1);
        lut->SetTableValue(k++, rgb[0], rgb[1], rgb[2], 1);
      }
      if (title.empty())
      {
        const std::size_t palette = ColourMaps().at("categorical").at("colours").size();
        title =
          c.name + ": " + std::to_string(ids.size() - (ids.count(-1) ? 1 : 0)) +
          " regions (grey: none)\n" +
          (used <= palette ? std::to_string(used) + " colours: neighbouring regions never alike"
                           : std::to_string(used) + " colours needed, the palette's " +
                               std::to_string(palette) + " repeat");
      }
      showBar = false;
    }
    else
    {
      // A continuous quantity: the range of the bulk (2nd to 98th
      // percentile), not of a few extreme vertices; a signed one on a
      // diverging map centred on 0.
      double lo = c.unit.empty() ? Percentile(v, 0.02) : 0.0, hi = Percentile(v, 0.98);
      const bool signedValues = lo < 0 && hi > 0;
      if (signedValues)
      {
        hi = std::max(-lo, hi);
        lo = -hi;
      }
      FillMap(lut, signedValues ? "diverging" : "sequential", lo, hi);
      if (title.empty())
        title =
          c.name + (c.unit.empty() ? "" : ", " + c.unit) + c.note + "\n" +
          (signedValues
              ? "signed, centred on 0, colours to the 98th percentile of |value| (" + Short(hi) +
                  ")"
              : "colours up to the 98th percentile (" + Short(hi) + "), above it the top colour");
      bar->SetNumberOfLabels(5);
    }
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    bar->SetLookupTable(lut);
    bar->SetTitle(c.unit.empty() ? c.name.c_str() : "%");
    bar->UnconstrainedFontSizeOn();
    bar->GetTitleTextProperty()->SetFontSize(static_cast<int>(16 * scale));
    bar->GetLabelTextProperty()->SetFontSize(static_cast<int>(14 * scale));
    bar->SetVisibility(showBar);
    bar->GetTitleTextProperty()->SetColor(0.1, 0.1, 0.1);
    bar->GetLabelTextProperty()->SetColor(0.1, 0.1, 0.1);
    bar->SetWidth(0.15);
    bar->SetHeight(0.7);
    bar->SetPosition(0.84, 0.1);
    bar->SetBarRatio(0.25);
    if (!IsId(c.values, c.name))
      bar->SetLabelFormat("%-#.3g");
    ren->AddActor2D(bar);
  }
  else
  {
    normals->Update();
    mapper->SetInputConnection(normals->GetOutputPort());
    mapper->ScalarVisibilityOff();
    if (title.empty())
      title = o.input;
  }
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetInterpolationToGouraud();
  actor->GetProperty()->SetColor(0.85, 0.85, 0.85);
  ren->AddActor(actor);
  auto win = Window(o, ren);
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(30);
  ren->GetActiveCamera()->Elevation(20);
  ren->ResetCamera();
  // The mesh framed below the title's lines and left of the colour bar.
  {
    const double scale = std::max(1.0, o.height / 480.0);
    const double lines = 1 + static_cast<double>(std::count(title.begin(), title.end(), '\n'));
    const double top = 1 - (16 + lines * 24) * scale / o.height;
    const double right = showBar ? 0.82 : 0.96;
    Frame(ren,
      mesh,
      static_cast<double>(o.width) / o.height,
      0.04,
      right,
      0.04,
      std::max(0.3, top - 0.02));
  }
  AddTitle(ren, title, o.height, 18);
  Save(win, o.output);
  return kExitOk;
}
} // namespace

int RenderPicture(const RenderOptions& o)
{
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    throw CliError(kExitUsage, "--size: width and height in [16, 8192]");
  if (static_cast<long long>(o.width) * o.height > kMaxRenderPixels)
    throw CliError(kExitUsage,
      "--size: at most " + std::to_string(kMaxRenderPixels / 1000000) +
        " million pixels (8K UHD, 7680x4320, fits)");
  if (o.output.size() < 4 || o.output.compare(o.output.size() - 4, 4, ".png") != 0)
    throw CliError(kExitUsage, o.output + ": the picture is a .png");
  if (o.extract_json.empty() && o.input.empty())
    throw CliError(kExitUsage, "render needs -i MESH or --extract-json FILE");
  DeclareInputFile(o.input, "the input mesh");
  DeclareInputFile(o.reference, "the reference");
  DeclareInputFile(o.extract_json, "the extraction's JSON");
  CheckOutputFile(o.output, "the picture");
  if (!o.extract_json.empty())
    return RenderSoftValues(o);
  return RenderMesh(o);
}
} // namespace meshmark
