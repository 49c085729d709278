// Fuzzes the reading of packing.h5 as `bond` does it (docs/file-formats.md): positions, radii,
// masses, then the particle checks.
#include "bond/bond.hpp"
#include "fuzz_common.hpp"
#include "io/hdf5.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return dembreak::fuzz::initialize_hdf5(); }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dembreak;
  return fuzz::read_one_file(fuzz::as_bytes(data, size), "packing", ".h5", [](const std::string& path) {
    const H5Reader in(path);
    in.require_kind("a packing.h5 from pack", {"pack"});
    const Vec3Array x = in.read_vec3("/particles/position");
    const std::vector<double> r = in.read_f64("/particles/radius", static_cast<std::int64_t>(x.size()));
    check_particles(x, r, path);
    if (in.has("/particles/mass")) (void)in.read_f64("/particles/mass", static_cast<std::int64_t>(x.size()));
    (void)in.attr_string("scene");
    (void)in.attr_int("seed");
  });
}
