// CSV rows of every IDL type through the generated field reflection: one column per
// scalar field (nested structs flattened with dots), sequences as one cell holding a JSON
// array. parse_row reverses it, typed by the same reflection, so a recorded trial can be
// replayed. Strings are quoted when needed (RFC 4180).
#pragma once

#include <dds/ddsc/dds_opcodes.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <string>
#include <vector>

#include "common/dds/json.hpp"

namespace cohelm::dds::csv {

/// Quotes a cell if it holds a comma, quote or newline.
std::string quote(const std::string& cell);
/// Splits one CSV line (no embedded newlines) into cells; false on a malformed quote.
bool split(const std::string& line, std::vector<std::string>& cells);

namespace detail {

template <class F>
void header_of(const std::string& prefix, std::vector<std::string>& out) {
  if constexpr (Reflected<F>) {
    F tmp{};
    msgs::Reflect<F>::fields(tmp, [&](const char* name, const auto& f) {
      header_of<std::remove_cvref_t<decltype(f)>>(prefix.empty() ? name : prefix + "." + name, out);
    });
  } else {
    out.push_back(prefix);
  }
}

inline std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

template <class F>
void cells_of(const F& f, std::vector<std::string>& out) {
  if constexpr (Reflected<F>) {
    msgs::Reflect<F>::fields(f, [&](const char*, const auto& x) { cells_of(x, out); });
  } else if constexpr (std::is_same_v<F, bool>) {
    out.emplace_back(f ? "true" : "false");
  } else if constexpr (std::is_floating_point_v<F>) {
    out.push_back(num(static_cast<double>(f)));  // shortest round-trip form; nan/inf as such
  } else if constexpr (std::is_integral_v<F>) {
    out.push_back(std::to_string(f));
  } else {
    const auto j = dds::detail::field_to_json(f);
    out.push_back(quote(j.is_string() ? j.template get<std::string>() : j.dump()));
  }
}

template <class F>
void parse_cells(const std::vector<std::string>& cells, std::size_t& i, F& f, const std::string& where) {
  if constexpr (Reflected<F>) {
    msgs::Reflect<F>::fields(
        f, [&](const char* name, auto& x) { parse_cells(cells, i, x, where + "." + name); });
  } else {
    if (i >= cells.size()) throw JsonError(where + ": missing column");
    const std::string& c = cells[i++];
    nlohmann::ordered_json j;
    if constexpr (std::is_same_v<F, bool>) {
      j = c == "true";
      if (c != "true" && c != "false") throw JsonError(where + ": '" + c + "' is not true or false");
    } else if constexpr (std::is_floating_point_v<F>) {
      if (c == "nan" || c == "inf" || c == "-inf") {
        j = c;
      } else {
        double v = 0;
        const auto r = std::from_chars(c.data(), c.data() + c.size(), v);
        if (r.ec != std::errc() || r.ptr != c.data() + c.size())
          throw JsonError(where + ": '" + c + "' is not a number");
        j = v;
      }
    } else if constexpr (std::is_integral_v<F> && !std::is_enum_v<F>) {
      try {
        j = nlohmann::ordered_json::parse(c);
      } catch (const std::exception&) {
        throw JsonError(where + ": '" + c + "' is not an integer");
      }
    } else if constexpr (ReflectedEnum<F> || std::is_array_v<F>) {
      j = c;
    } else {
      try {
        j = nlohmann::ordered_json::parse(c);
      } catch (const std::exception&) {
        throw JsonError(where + ": not a JSON array");
      }
    }
    dds::detail::field_from_json(j, f, where);
  }
}

}  // namespace detail

/// Column names of T, nested fields as "a.b".
template <class T>
std::vector<std::string> header() {
  std::vector<std::string> h;
  detail::header_of<T>("", h);
  return h;
}

/// The cells of one sample, in header() order.
template <class T>
std::vector<std::string> row(const T& v) {
  std::vector<std::string> cells;
  detail::cells_of(v, cells);
  return cells;
}

/// True for an @appendable T (its serialized form is delimited: idlc's ops start with
/// DDS_OP_DLC): newer versions of the type may add fields at its end.
template <class T>
bool appendable() {
  return msgs::Reflect<T>::descriptor()->m_ops[0] == DDS_OP_DLC;
}

/// How many of header<T>()'s columns a recorded header (recv_ns column excluded) holds:
/// all of them when it is header<T>(); for an @appendable T also a shorter prefix of it (a
/// recording made before fields were appended: pad_row gives those their defaults); 0 when
/// it fits neither (other or reordered columns, or more columns than T has).
template <class T>
std::size_t columns_recorded(const std::vector<std::string>& recorded) {
  const std::vector<std::string> expect = header<T>();
  if (recorded.empty() || recorded.size() > expect.size()) return 0;
  if (recorded.size() < expect.size() && !appendable<T>()) return 0;
  return std::equal(recorded.begin(), recorded.end(), expect.begin()) ? recorded.size() : 0;
}

/// Appends the default cells of T's columns from `present` on to a row holding `first`
/// leading cells and the first `present` columns of T (columns_recorded).
template <class T>
void pad_row(std::vector<std::string>& cells, std::size_t first, std::size_t present) {
  if (cells.size() != first + present) return;  // parse_row names what is missing
  T zero{};
  const std::vector<std::string> defaults = row(zero);
  cells.insert(cells.end(), defaults.begin() + static_cast<std::ptrdiff_t>(present), defaults.end());
}

/// Fills v from cells[first ..] in header() order. Throws JsonError naming the column.
template <class T>
void parse_row(const std::vector<std::string>& cells, std::size_t first, T& v) {
  std::size_t i = first;
  detail::parse_cells(cells, i, v, std::string(msgs::Reflect<T>::type_name));
}

}  // namespace cohelm::dds::csv
