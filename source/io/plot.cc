// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/io/picture.h>
#include <cfm/io/plot.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace cfm::io
{
  namespace
  {
    using Glyph = std::array<std::uint8_t, 7>; // 7 rows of 5 bits, top row first

    const std::map<char, Glyph> &font()
    {
      static const std::map<char, Glyph> f = {
        {' ', {0, 0, 0, 0, 0, 0, 0}},
        {'0', {0b01110, 0b10001, 0b10011, 0b10101, 0b11001, 0b10001, 0b01110}},
        {'1', {0b00100, 0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110}},
        {'2', {0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b01000, 0b11111}},
        {'3', {0b11111, 0b00010, 0b00100, 0b00010, 0b00001, 0b10001, 0b01110}},
        {'4', {0b00010, 0b00110, 0b01010, 0b10010, 0b11111, 0b00010, 0b00010}},
        {'5', {0b11111, 0b10000, 0b11110, 0b00001, 0b00001, 0b10001, 0b01110}},
        {'6', {0b00110, 0b01000, 0b10000, 0b11110, 0b10001, 0b10001, 0b01110}},
        {'7', {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b01000, 0b01000}},
        {'8', {0b01110, 0b10001, 0b10001, 0b01110, 0b10001, 0b10001, 0b01110}},
        {'9', {0b01110, 0b10001, 0b10001, 0b01111, 0b00001, 0b00010, 0b01100}},
        {'A', {0b01110, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001}},
        {'B', {0b11110, 0b10001, 0b10001, 0b11110, 0b10001, 0b10001, 0b11110}},
        {'C', {0b01110, 0b10001, 0b10000, 0b10000, 0b10000, 0b10001, 0b01110}},
        {'D', {0b11100, 0b10010, 0b10001, 0b10001, 0b10001, 0b10010, 0b11100}},
        {'E', {0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b11111}},
        {'F', {0b11111, 0b10000, 0b10000, 0b11110, 0b10000, 0b10000, 0b10000}},
        {'G', {0b01110, 0b10001, 0b10000, 0b10111, 0b10001, 0b10001, 0b01111}},
        {'H', {0b10001, 0b10001, 0b10001, 0b11111, 0b10001, 0b10001, 0b10001}},
        {'I', {0b01110, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110}},
        {'J', {0b00111, 0b00010, 0b00010, 0b00010, 0b00010, 0b10010, 0b01100}},
        {'K', {0b10001, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010, 0b10001}},
        {'L', {0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b10000, 0b11111}},
        {'M', {0b10001, 0b11011, 0b10101, 0b10101, 0b10001, 0b10001, 0b10001}},
        {'N', {0b10001, 0b10001, 0b11001, 0b10101, 0b10011, 0b10001, 0b10001}},
        {'O', {0b01110, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110}},
        {'P', {0b11110, 0b10001, 0b10001, 0b11110, 0b10000, 0b10000, 0b10000}},
        {'Q', {0b01110, 0b10001, 0b10001, 0b10001, 0b10101, 0b10010, 0b01101}},
        {'R', {0b11110, 0b10001, 0b10001, 0b11110, 0b10100, 0b10010, 0b10001}},
        {'S', {0b01111, 0b10000, 0b10000, 0b01110, 0b00001, 0b00001, 0b11110}},
        {'T', {0b11111, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100}},
        {'U', {0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01110}},
        {'V', {0b10001, 0b10001, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100}},
        {'W', {0b10001, 0b10001, 0b10001, 0b10101, 0b10101, 0b10101, 0b01010}},
        {'X', {0b10001, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001, 0b10001}},
        {'Y', {0b10001, 0b10001, 0b10001, 0b01010, 0b00100, 0b00100, 0b00100}},
        {'Z', {0b11111, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b11111}},
        {'a', {0b00000, 0b00000, 0b01110, 0b00001, 0b01111, 0b10001, 0b01111}},
        {'b', {0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b11110}},
        {'c', {0b00000, 0b00000, 0b01110, 0b10000, 0b10000, 0b10001, 0b01110}},
        {'d', {0b00001, 0b00001, 0b01101, 0b10011, 0b10001, 0b10001, 0b01111}},
        {'e', {0b00000, 0b00000, 0b01110, 0b10001, 0b11111, 0b10000, 0b01110}},
        {'f', {0b00110, 0b01001, 0b01000, 0b11100, 0b01000, 0b01000, 0b01000}},
        {'g', {0b00000, 0b01111, 0b10001, 0b10001, 0b01111, 0b00001, 0b01110}},
        {'h', {0b10000, 0b10000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001}},
        {'i', {0b00100, 0b00000, 0b01100, 0b00100, 0b00100, 0b00100, 0b01110}},
        {'j', {0b00010, 0b00000, 0b00110, 0b00010, 0b00010, 0b10010, 0b01100}},
        {'k', {0b10000, 0b10000, 0b10010, 0b10100, 0b11000, 0b10100, 0b10010}},
        {'l', {0b01100, 0b00100, 0b00100, 0b00100, 0b00100, 0b00100, 0b01110}},
        {'m', {0b00000, 0b00000, 0b11010, 0b10101, 0b10101, 0b10001, 0b10001}},
        {'n', {0b00000, 0b00000, 0b10110, 0b11001, 0b10001, 0b10001, 0b10001}},
        {'o', {0b00000, 0b00000, 0b01110, 0b10001, 0b10001, 0b10001, 0b01110}},
        {'p', {0b00000, 0b00000, 0b11110, 0b10001, 0b11110, 0b10000, 0b10000}},
        {'q', {0b00000, 0b00000, 0b01101, 0b10011, 0b01111, 0b00001, 0b00001}},
        {'r', {0b00000, 0b00000, 0b10110, 0b11001, 0b10000, 0b10000, 0b10000}},
        {'s', {0b00000, 0b00000, 0b01110, 0b10000, 0b01110, 0b00001, 0b11110}},
        {'t', {0b01000, 0b01000, 0b11100, 0b01000, 0b01000, 0b01001, 0b00110}},
        {'u', {0b00000, 0b00000, 0b10001, 0b10001, 0b10001, 0b10011, 0b01101}},
        {'v', {0b00000, 0b00000, 0b10001, 0b10001, 0b10001, 0b01010, 0b00100}},
        {'w', {0b00000, 0b00000, 0b10001, 0b10001, 0b10101, 0b10101, 0b01010}},
        {'x', {0b00000, 0b00000, 0b10001, 0b01010, 0b00100, 0b01010, 0b10001}},
        {'y', {0b00000, 0b00000, 0b10001, 0b10001, 0b01111, 0b00001, 0b01110}},
        {'z', {0b00000, 0b00000, 0b11111, 0b00010, 0b00100, 0b01000, 0b11111}},
        {'.', {0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b01100}},
        {',', {0b00000, 0b00000, 0b00000, 0b00000, 0b01100, 0b00100, 0b01000}},
        {'-', {0b00000, 0b00000, 0b00000, 0b11111, 0b00000, 0b00000, 0b00000}},
        {'+', {0b00000, 0b00100, 0b00100, 0b11111, 0b00100, 0b00100, 0b00000}},
        {'(', {0b00010, 0b00100, 0b01000, 0b01000, 0b01000, 0b00100, 0b00010}},
        {')', {0b01000, 0b00100, 0b00010, 0b00010, 0b00010, 0b00100, 0b01000}},
        {'[', {0b01110, 0b01000, 0b01000, 0b01000, 0b01000, 0b01000, 0b01110}},
        {']', {0b01110, 0b00010, 0b00010, 0b00010, 0b00010, 0b00010, 0b01110}},
        {'/', {0b00000, 0b00001, 0b00010, 0b00100, 0b01000, 0b10000, 0b00000}},
        {'%', {0b11000, 0b11001, 0b00010, 0b00100, 0b01000, 0b10011, 0b00011}},
        {':', {0b00000, 0b01100, 0b01100, 0b00000, 0b01100, 0b01100, 0b00000}},
        {'=', {0b00000, 0b00000, 0b11111, 0b00000, 0b11111, 0b00000, 0b00000}},
        {'_', {0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b00000, 0b11111}},
        {'\'', {0b01100, 0b00100, 0b01000, 0b00000, 0b00000, 0b00000, 0b00000}},
        {'<', {0b00010, 0b00100, 0b01000, 0b10000, 0b01000, 0b00100, 0b00010}},
        {'>', {0b01000, 0b00100, 0b00010, 0b00001, 0b00010, 0b00100, 0b01000}},
        {'?', {0b01110, 0b10001, 0b00001, 0b00010, 0b00100, 0b00000, 0b00100}},
      };
      return f;
    }

    class Canvas
    {
    public:
      Canvas(unsigned w, unsigned h) : w(w), h(h), rgb(3 * std::size_t(w) * h, 255) {}

      void pixel(int x, int y, const std::array<std::uint8_t, 3> &c)
      {
        if (x >= 0 && y >= 0 && x < int(w) && y < int(h))
          std::copy(c.begin(), c.end(), rgb.begin() + 3 * (std::size_t(y) * w + x));
      }

      void line(double x0, double y0, double x1, double y1, const std::array<std::uint8_t, 3> &c,
                int thick = 1)
      {
        const int steps = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
        for (int s = 0; s <= steps; ++s)
          {
            const double x = x0 + (x1 - x0) * s / steps, y = y0 + (y1 - y0) * s / steps;
            for (int dx = 0; dx < thick; ++dx)
              for (int dy = 0; dy < thick; ++dy)
                pixel(int(std::lround(x)) + dx - thick / 2, int(std::lround(y)) + dy - thick / 2, c);
          }
      }

      /// Text at scale `s` from (x, y) (its top-left), or upwards from (x, y) (its
      /// bottom-left) when vertical.
      void text(int x, int y, const std::string &t, int s, bool vertical = false,
                const std::array<std::uint8_t, 3> &c = {0, 0, 0})
      {
        for (std::size_t k = 0; k < t.size(); ++k)
          {
            const auto  it = font().find(t[k]);
            const Glyph &g = it != font().end() ? it->second : font().at('?');
            for (int row = 0; row < 7; ++row)
              for (int col = 0; col < 5; ++col)
                if (g[row] & (1 << (4 - col)))
                  for (int a = 0; a < s; ++a)
                    for (int b = 0; b < s; ++b)
                      {
                        const int gx = int(k) * 6 * s + col * s + a, gy = row * s + b;
                        if (vertical)
                          pixel(x + gy, y - gx, c);
                        else
                          pixel(x + gx, y + gy, c);
                      }
          }
      }

      static int text_width(const std::string &t, int s) { return int(t.size()) * 6 * s - s; }

      unsigned                  w, h;
      std::vector<std::uint8_t> rgb;
    };

    /// Round tick positions covering [lo, hi], about six of them.
    std::vector<double> ticks(const double lo, const double hi)
    {
      const double raw = (hi - lo) / 6, mag = std::pow(10.0, std::floor(std::log10(raw)));
      double       step = mag;
      for (const double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw)
          {
            step = m * mag;
            break;
          }
      std::vector<double> t;
      for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
        t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
      return t;
    }

    std::string tick_label(const double v)
    {
      char b[32];
      std::snprintf(b, sizeof b, "%.4g", v);
      return b;
    }
  } // namespace

  void write_plot(const std::string &file, const std::string &title, const std::string &x_title,
                  const std::string &y_title, const std::vector<Curve> &curves,
                  const unsigned width, const unsigned height)
  {
    double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
    for (const auto &c : curves)
      for (std::size_t i = 0; i < std::min(c.x.size(), c.y.size()); ++i)
        if (std::isfinite(c.x[i]) && std::isfinite(c.y[i]))
          {
            xlo = std::min(xlo, c.x[i]), xhi = std::max(xhi, c.x[i]);
            ylo = std::min(ylo, c.y[i]), yhi = std::max(yhi, c.y[i]);
          }
    if (!(xlo <= xhi) || !(ylo <= yhi))
      return; // nothing to draw
    if (ylo > 0)
      ylo = 0;
    if (xlo > 0 && xlo < 0.2 * (xhi - xlo))
      xlo = 0;
    if (xhi == xlo)
      xhi = xlo + 1;
    if (yhi == ylo)
      yhi = ylo + 1;
    const double pad = 0.04 * (yhi - ylo);
    yhi += pad;
    if (ylo < 0)
      ylo -= pad;

    Canvas     c(width, height);
    const int  s = 2; // font scale
    const int  left = 110, right = 30, top = 50, bottom = 80;
    const int  pw = int(width) - left - right, ph = int(height) - top - bottom;
    const auto X = [&](double x) { return left + (x - xlo) / (xhi - xlo) * pw; };
    const auto Y = [&](double y) { return top + ph - (y - ylo) / (yhi - ylo) * ph; };
    const std::array<std::uint8_t, 3> grid{225, 225, 225}, axis{0, 0, 0};

    for (const double t : ticks(xlo, xhi))
      {
        c.line(X(t), top, X(t), top + ph, grid);
        c.line(X(t), top + ph, X(t), top + ph + 6, axis);
        const auto l = tick_label(t);
        c.text(int(X(t)) - Canvas::text_width(l, s) / 2, top + ph + 12, l, s);
      }
    for (const double t : ticks(ylo, yhi))
      {
        c.line(left, Y(t), left + pw, Y(t), grid);
        c.line(left - 6, Y(t), left, Y(t), axis);
        const auto l = tick_label(t);
        c.text(left - 12 - Canvas::text_width(l, s), int(Y(t)) - 7, l, s);
      }
    c.line(left, top, left, top + ph, axis, 2);
    c.line(left, top + ph, left + pw, top + ph, axis, 2);
    c.line(left, top, left + pw, top, axis);
    c.line(left + pw, top, left + pw, top + ph, axis);

    for (const auto &cv : curves)
      for (std::size_t i = 0; i < std::min(cv.x.size(), cv.y.size()); ++i)
        {
          if (cv.line && i > 0 && std::isfinite(cv.x[i - 1] + cv.y[i - 1] + cv.x[i] + cv.y[i]))
            c.line(X(cv.x[i - 1]), Y(cv.y[i - 1]), X(cv.x[i]), Y(cv.y[i]), cv.colour, 2);
          if (cv.markers && std::isfinite(cv.x[i] + cv.y[i]))
            {
              const double x = X(cv.x[i]), y = Y(cv.y[i]), r = 5;
              c.line(x - r, y - r, x + r, y - r, cv.colour, 2);
              c.line(x + r, y - r, x + r, y + r, cv.colour, 2);
              c.line(x + r, y + r, x - r, y + r, cv.colour, 2);
              c.line(x - r, y + r, x - r, y - r, cv.colour, 2);
            }
        }

    c.text(left + (pw - Canvas::text_width(title, s)) / 2, 16, title, s);
    c.text(left + (pw - Canvas::text_width(x_title, s)) / 2, int(height) - 34, x_title, s);
    c.text(14, top + (ph + Canvas::text_width(y_title, s)) / 2, y_title, s, true);
    // Legend, top left inside the axes.
    int row = 0;
    for (const auto &cv : curves)
      if (!cv.label.empty())
        {
          const int y = top + 12 + 22 * row++;
          if (cv.line)
            c.line(left + 14, y + 7, left + 44, y + 7, cv.colour, 3);
          else
            for (int d = -5; d <= 5; d += 10)
              c.line(left + 24, y + 7 + d, left + 34, y + 7 + d, cv.colour, 2),
                c.line(left + 29 + d, y + 2, left + 29 + d, y + 12, cv.colour, 2);
          c.text(left + 52, y, cv.label, s);
        }
    write_png(file, width, height, c.rgb);
  }
} // namespace cfm::io
