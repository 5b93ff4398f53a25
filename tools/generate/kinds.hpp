// The scene kinds, by name and in a stable order.
#pragma once

#include <array>
#include <string_view>

namespace peel::generate::detail {

constexpr std::array<std::string_view, 6> kKindNames = {"circles", "nested", "arcs", "mixed", "lattice", "figure8"};
enum class Kind { circles, nested, arcs, mixed, lattice, figure8 };

}  // namespace peel::generate::detail
