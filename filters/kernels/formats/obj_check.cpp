// SPDX-License-Identifier: GPL-3.0-or-later
// The OBJ pre-pass before VTK's OBJ reader (mesh_readers.h).
#include "formats/mesh_readers.h"

#include "formats/byte_cursor.h"
#include "formats/text.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

namespace meshmark
{
using namespace parse;

void CheckObj(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  // First the vertex count, so that face indices can be checked.
  std::uint64_t nv = 0;
  auto lines = [&](auto&& fn)
  {
    const char* p = bytes.data();
    const char* e = p + bytes.size();
    std::size_t lineNo = 0;
    while (p < e)
    {
      const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(e - p)));
      const char* le = nl ? nl : e;
      ++lineNo;
      const char* q = p;
      while (q < le && (*q == ' ' || *q == '\t'))
        ++q;
      fn(q, le, lineNo);
      p = le + 1;
    }
  };
  auto fail = [&](std::size_t lineNo, const std::string& what)
  { throw InputError(name + ": line " + std::to_string(lineNo) + ": " + what); };
  lines(
    [&](const char* q, const char* le, std::size_t lineNo)
    {
      if (le - q < 2 || q[0] != 'v' || (q[1] != ' ' && q[1] != '\t'))
        return;
      if (++nv > limits.max_vertices)
        fail(lineNo, "more vertices than the limit of " + std::to_string(limits.max_vertices));
      q += 2;
      for (int c = 0; c < 3; ++c)
      {
        while (q < le && (*q == ' ' || *q == '\t'))
          ++q;
        double v;
        auto r = ScanNumber(q, le, v);
        if (r.ec != std::errc() || !std::isfinite(v))
          fail(lineNo, "vertex coordinate is not a finite number");
        q = r.ptr;
      }
    });
  std::uint64_t corners = 0;
  lines(
    [&](const char* q, const char* le, std::size_t lineNo)
    {
      if (le - q < 2 || (q[0] != 'f' && q[0] != 'l' && q[0] != 'p') ||
          (q[1] != ' ' && q[1] != '\t'))
        return;
      q += 2;
      for (;;)
      {
        while (q < le && (*q == ' ' || *q == '\t' || *q == '\r'))
          ++q;
        if (q >= le)
          break;
        // v, v/vt, v//vn or v/vt/vn: each index a nonzero integer in range.
        for (int part = 0; part < 3 && q < le && *q != ' ' && *q != '\t' && *q != '\r'; ++part)
        {
          if (*q == '/')
          {
            ++q;
            continue;
          }
          long long idx = 0;
          auto r = std::from_chars(q, le, idx);
          if (r.ec != std::errc())
            fail(lineNo, "bad face index");
          if (part == 0 && (idx == 0 || (idx > 0 && static_cast<std::uint64_t>(idx) > nv) ||
                             (idx < 0 && static_cast<std::uint64_t>(-(idx + 1)) >= nv)))
            fail(lineNo,
              "face index " + std::to_string(idx) + " is outside the " + std::to_string(nv) +
                " vertices");
          q = r.ptr;
          if (q < le && *q == '/')
            ++q;
        }
        if (++corners > 3 * limits.MaxFaces())
          fail(lineNo, "more face corners than the limit");
      }
    });
}
} // namespace meshmark
