#pragma once
// The words of the part options whose values are enums: the one place each is written. The
// command line's checks, its parsing and the report's settings all read these tables.

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

#include "cad/load_sheet.hpp"
#include "export/bend_lines.hpp"
#include "export/dxf.hpp"
#include "export/orient.hpp"
#include "flatten/flatten.hpp"
#include "sheet/sheet.hpp"

namespace blankflat::app {

template <class Enum>
struct OptionWord {
  std::string_view word;
  Enum value;
};

/// In the order the help lists them; the first is the default.
inline constexpr std::array kSideWords{OptionWord<SolidSide>{"neutral", SolidSide::neutral},
                                       OptionWord<SolidSide>{"inner", SolidSide::inner},
                                       OptionWord<SolidSide>{"outer", SolidSide::outer}};
inline constexpr std::array kFormsWords{OptionWord<FormHandling>{"stretch", FormHandling::stretch},
                                        OptionWord<FormHandling>{"outline", FormHandling::outline}};
inline constexpr std::array kHolesWords{OptionWord<HoleHandling>{"auto", HoleHandling::automatic},
                                        OptionWord<HoleHandling>{"fill", HoleHandling::fill},
                                        OptionWord<HoleHandling>{"keep", HoleHandling::keep}};
inline constexpr std::array kMethodWords{
    OptionWord<FlattenMethod>{"default", FlattenMethod::standard},
    OptionWord<FlattenMethod>{"paper", FlattenMethod::paper},
    OptionWord<FlattenMethod>{"onestep", FlattenMethod::onestep}};
/// Read whatever their case.
inline constexpr std::array kDxfVersionWords{OptionWord<DxfVersion>{"R2000", DxfVersion::r2000},
                                             OptionWord<DxfVersion>{"R12", DxfVersion::r12}};
inline constexpr std::array kOrientWords{
    OptionWord<Orientation>{"min-rect", Orientation::min_rectangle},
    OptionWord<Orientation>{"keep", Orientation::keep},
    OptionWord<Orientation>{"direction", Orientation::direction}};
inline constexpr std::array kBendLinesWords{
    OptionWord<BendLineStyle>{"center", BendLineStyle::center},
    OptionWord<BendLineStyle>{"tangent", BendLineStyle::tangent},
    OptionWord<BendLineStyle>{"both", BendLineStyle::both},
    OptionWord<BendLineStyle>{"none", BendLineStyle::none}};

/// The table's words, for CLI::IsMember.
template <class Enum, std::size_t N>
std::vector<std::string> words_of(const std::array<OptionWord<Enum>, N>& table) {
  std::vector<std::string> words;
  for (const OptionWord<Enum>& entry : table) words.emplace_back(entry.word);
  return words;
}

/// The value of `word` (any case), or the table's first (its default) for a word not in it,
/// which the command line's check has refused already.
template <class Enum, std::size_t N>
Enum value_of(const std::array<OptionWord<Enum>, N>& table, std::string_view word) {
  const auto same = [word](std::string_view known) {
    return std::equal(known.begin(), known.end(), word.begin(), word.end(), [](char a, char b) {
      return std::tolower(static_cast<unsigned char>(a)) ==
             std::tolower(static_cast<unsigned char>(b));
    });
  };
  for (const OptionWord<Enum>& entry : table)
    if (same(entry.word)) return entry.value;
  return table.front().value;
}

/// The word of `value`.
template <class Enum, std::size_t N>
std::string word_of(const std::array<OptionWord<Enum>, N>& table, Enum value) {
  for (const OptionWord<Enum>& entry : table)
    if (entry.value == value) return std::string(entry.word);
  return std::string(table.front().word);
}

}  // namespace blankflat::app
