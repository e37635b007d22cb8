// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A small PNG writer (zlib) and a line rasteriser.
#include <cfm/dynamics/parallel.h>
#include <cfm/io/picture.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <vector>

#include <zlib.h>

namespace cfm::io
{
  namespace
  {
    std::uint32_t crc32(const std::uint8_t *data, std::size_t n, std::uint32_t crc = 0)
    {
      static std::array<std::uint32_t, 256> table = [] {
        std::array<std::uint32_t, 256> t{};
        for (std::uint32_t i = 0; i < 256; ++i)
          {
            std::uint32_t c = i;
            for (int k = 0; k < 8; ++k)
              c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
          }
        return t;
      }();
      crc = ~crc;
      for (std::size_t i = 0; i < n; ++i)
        crc = table[(crc ^ data[i]) & 0xff] ^ (crc >> 8);
      return ~crc;
    }

    void put32(std::vector<std::uint8_t> &v, std::uint32_t x)
    {
      for (int s = 24; s >= 0; s -= 8)
        v.push_back(std::uint8_t(x >> s));
    }

    void chunk(std::ofstream &out, const char *type, const std::vector<std::uint8_t> &data)
    {
      std::vector<std::uint8_t> c;
      put32(c, std::uint32_t(data.size()));
      c.insert(c.end(), type, type + 4);
      c.insert(c.end(), data.begin(), data.end());
      put32(c, crc32(c.data() + 4, c.size() - 4));
      out.write(reinterpret_cast<const char *>(c.data()), std::streamsize(c.size()));
    }

  } // namespace

  void write_png(const std::string &file, unsigned w, unsigned h, const std::vector<std::uint8_t> &rgb)
  {
      std::vector<std::uint8_t> raw; // filter byte 0 + RGB per row
      raw.reserve((3 * w + 1) * h);
      for (unsigned y = 0; y < h; ++y)
        {
          raw.push_back(0);
          raw.insert(raw.end(), rgb.begin() + 3 * w * y, rgb.begin() + 3 * w * (y + 1));
        }
      uLongf                    size = compressBound(uLong(raw.size()));
      std::vector<std::uint8_t> z(size);
      if (compress2(z.data(), &size, raw.data(), uLong(raw.size()), 6) != Z_OK)
        return; // a picture is a convenience: never fail a run over it
      z.resize(size);
      std::ofstream out(file, std::ios::binary);
      const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
      out.write(reinterpret_cast<const char *>(signature), 8);
      std::vector<std::uint8_t> header;
      put32(header, w), put32(header, h);
      header.insert(header.end(), {8, 2, 0, 0, 0}); // 8-bit RGB
      chunk(out, "IHDR", header);
      chunk(out, "IDAT", z);
      chunk(out, "IEND", std::vector<std::uint8_t>());
  }

  CrackPicture gather_crack_picture(const model::Model &m, const dynamics::ExplicitSolver &solver)
  {
    const auto &ranks = solver.ranks();
    // This rank's share: a part its owned cells and points, a replicated model
    // rank 0 all of them.
    const bool        draws = m.partitioned || ranks.rank == 0;
    const std::size_t cells = !draws ? 0 : m.partitioned ? m.owned_cells : m.n_cells;
    const std::size_t points = !draws ? 0 : m.partitioned ? m.owned_points : m.n_interface_points;
    const double      total_cells = double(m.partitioned ? m.total_cells : m.n_cells);
    CrackPicture      out;
    double            box[4] = {-1e300, -1e300, -1e300, -1e300}; // -lo, hi
    for (std::size_t c = 0; c < cells; ++c)
      for (int j = 0; j < 3; ++j)
        for (int d = 0; d < 2; ++d)
          {
            const double x = m.reference_position[2 * m.cell_nodes[3 * c + j] + d];
            box[d] = std::max(box[d], -x), box[2 + d] = std::max(box[2 + d], x);
          }
    dynamics::max_over_ranks(box, 4, ranks);
    out.lo[0] = -box[0], out.lo[1] = -box[1], out.hi[0] = box[2], out.hi[1] = box[3];
    std::vector<double> mine;
    const auto          add = [&](const unsigned a, const unsigned b, const double kind) {
      mine.insert(mine.end(), {m.reference_position[2 * a], m.reference_position[2 * a + 1],
                               m.reference_position[2 * b], m.reference_position[2 * b + 1], kind});
    };
    if (total_cells <= 20000) // more edges than can be drawn legibly otherwise
      for (std::size_t c = 0; c < cells; ++c)
        for (int j = 0; j < 3; ++j)
          add(m.cell_nodes[3 * c + j], m.cell_nodes[3 * c + (j + 1) % 3], 0);
    for (std::size_t p = 0; p + 1 < points; p += 2) // an edge's two points
      {
        const auto  h0 = solver.history(p), h1 = solver.history(p + 1);
        const auto &law = *m.laws[m.point_law[p]];
        if (h0.broken || h1.broken)
          add(m.point_nodes[2 * p], m.point_nodes[2 * (p + 1)], 2);
        else if (law.damage(h0) > 0 || law.damage(h1) > 0)
          add(m.point_nodes[2 * p], m.point_nodes[2 * (p + 1)], 1);
      }
    out.segments = dynamics::gather_to_root(mine, ranks);
    return out;
  }

  void write_crack_picture(const std::string &file, const CrackPicture &picture, const unsigned width)
  {
    const double *lo = picture.lo, *hi = picture.hi;
    const double  margin = 10, scale = (width - 2 * margin) / std::max(hi[0] - lo[0], 1e-300);
    const unsigned height = unsigned(std::ceil((hi[1] - lo[1]) * scale + 2 * margin));
    std::vector<std::uint8_t> rgb(3 * width * height, 255);
    auto line = [&](const double *p, const double *q, std::array<std::uint8_t, 3> c, int thick) {
      const double x0 = margin + (p[0] - lo[0]) * scale, y0 = height - margin - (p[1] - lo[1]) * scale;
      const double x1 = margin + (q[0] - lo[0]) * scale, y1 = height - margin - (q[1] - lo[1]) * scale;
      const int    steps = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
      for (int s = 0; s <= steps; ++s)
        {
          const double x = x0 + (x1 - x0) * s / steps, y = y0 + (y1 - y0) * s / steps;
          for (int dx = 0; dx < thick; ++dx)
            for (int dy = 0; dy < thick; ++dy)
              {
                const int px = int(x) + dx - thick / 2, py = int(y) + dy - thick / 2;
                if (px >= 0 && py >= 0 && px < int(width) && py < int(height))
                  std::copy(c.begin(), c.end(), rgb.begin() + 3 * (std::size_t(py) * width + px));
              }
        }
    };
    // Mesh edges, then damaged interfaces, then broken ones on top.
    const std::array<std::uint8_t, 3> colour[3] = {{215, 215, 215}, {240, 150, 30}, {0, 0, 0}};
    const int                         thickness[3] = {1, 2, 3};
    const auto                       &z = picture.segments;
    for (int kind = 0; kind < 3; ++kind)
      for (std::size_t k = 0; k + 4 < z.size(); k += 5)
        if (int(z[k + 4]) == kind)
          line(&z[k], &z[k + 2], colour[kind], thickness[kind]);
    write_png(file, width, height, rgb);
  }
} // namespace cfm::io
