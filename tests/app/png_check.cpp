// magcone-png-check: asserts that a screenshot of the app is not blank and shows its panels.
//   magcone-png-check FILE.png --size WxH
//       [--region NAME X0 Y0 X1 Y1 MIN_COLOURS]...       (fractions of the image size)
//       [--colour NAME R G B REGION MIN_PIXELS]...       (pixels within 12 per channel)
// A region passes when it holds at least MIN_COLOURS distinct colours (a blank or single-
// colour panel has one or two); a colour passes when at least MIN_PIXELS pixels of the
// region are near it (e.g. the cone's cyan in the 3D view). Prints every figure; exits 1 on
// the first failed check list, 2 on bad arguments or an unreadable file.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <stb/stb_image.h>

namespace {

struct Region {
  double x0, y0, x1, y1;
  long min_colours;
};
struct Colour {
  std::string name;
  int r, g, b;
  std::string region;
  long min_pixels;
};

int usage(const std::string& why) {
  std::fprintf(stderr, "magcone-png-check: %s\n", why.c_str());
  return 2;
}

bool to_double(const char* s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s, &end);
  return end != s && *end == '\0';
}
bool to_long(const char* s, long* out) {
  char* end = nullptr;
  *out = std::strtol(s, &end, 10);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("usage: magcone-png-check FILE.png --size WxH [--region ...] [--colour ...]");
  const std::string path = argv[1];
  int want_w = -1, want_h = -1;
  std::map<std::string, Region> regions;
  std::vector<std::string> region_order;
  std::vector<Colour> colours;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%dx%d", &want_w, &want_h) != 2) return usage("bad --size " + std::string(argv[i]));
    } else if (a == "--region" && i + 6 < argc) {
      Region r{};
      const std::string name = argv[i + 1];
      if (!to_double(argv[i + 2], &r.x0) || !to_double(argv[i + 3], &r.y0) || !to_double(argv[i + 4], &r.x1) ||
          !to_double(argv[i + 5], &r.y1) || !to_long(argv[i + 6], &r.min_colours) || r.x0 >= r.x1 || r.y0 >= r.y1)
        return usage("bad --region " + name);
      regions[name] = r;
      region_order.push_back(name);
      i += 6;
    } else if (a == "--colour" && i + 6 < argc) {
      Colour c;
      c.name = argv[i + 1];
      long r = 0, g = 0, b = 0;
      if (!to_long(argv[i + 2], &r) || !to_long(argv[i + 3], &g) || !to_long(argv[i + 4], &b) ||
          !to_long(argv[i + 6], &c.min_pixels))
        return usage("bad --colour " + c.name);
      c.r = static_cast<int>(r), c.g = static_cast<int>(g), c.b = static_cast<int>(b);
      c.region = argv[i + 5];
      colours.push_back(c);
      i += 6;
    } else {
      return usage("unknown or incomplete argument '" + a + "'");
    }
  }
  for (const auto& c : colours)
    if (!regions.count(c.region) && c.region != "all") return usage("--colour " + c.name + ": unknown region " + c.region);
  regions["all"] = Region{0, 0, 1, 1, 64};  // the whole image: never near-uniform
  region_order.insert(region_order.begin(), "all");

  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(path.c_str(), &w, &h, &n, 3);
  if (!px) return usage("cannot read " + path + ": " + (stbi_failure_reason() ? stbi_failure_reason() : "?"));
  bool ok = true;
  std::printf("%s: %dx%d\n", path.c_str(), w, h);
  if (want_w > 0 && (w != want_w || h != want_h)) {
    std::printf("FAIL size %dx%d, expected %dx%d\n", w, h, want_w, want_h);
    ok = false;
  }
  auto bounds = [&](const Region& r, int* x0, int* y0, int* x1, int* y1) {
    *x0 = static_cast<int>(r.x0 * w), *x1 = static_cast<int>(r.x1 * w);
    *y0 = static_cast<int>(r.y0 * h), *y1 = static_cast<int>(r.y1 * h);
  };
  for (const auto& name : region_order) {
    const Region& r = regions[name];
    int x0, y0, x1, y1;
    bounds(r, &x0, &y0, &x1, &y1);
    std::set<unsigned> distinct;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const unsigned char* p = px + 3 * (static_cast<long>(y) * w + x);
        distinct.insert((unsigned(p[0]) << 16) | (unsigned(p[1]) << 8) | p[2]);
      }
    const bool pass = static_cast<long>(distinct.size()) >= r.min_colours;
    std::printf("%s region %-10s %zu distinct colours (need %ld)\n", pass ? "ok  " : "FAIL", name.c_str(),
                distinct.size(), r.min_colours);
    ok = ok && pass;
  }
  for (const auto& c : colours) {
    int x0, y0, x1, y1;
    bounds(regions[c.region], &x0, &y0, &x1, &y1);
    long count = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const unsigned char* p = px + 3 * (static_cast<long>(y) * w + x);
        if (std::abs(p[0] - c.r) <= 12 && std::abs(p[1] - c.g) <= 12 && std::abs(p[2] - c.b) <= 12) ++count;
      }
    const bool pass = count >= c.min_pixels;
    std::printf("%s colour %-10s (%d,%d,%d) in %s: %ld pixels (need %ld)\n", pass ? "ok  " : "FAIL", c.name.c_str(),
                c.r, c.g, c.b, c.region.c_str(), count, c.min_pixels);
    ok = ok && pass;
  }
  stbi_image_free(px);
  return ok ? 0 : 1;
}
