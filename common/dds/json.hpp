// JSON views of every IDL type, through the generated field reflection (msgs_reflect.hpp):
// one object per sample with every field, enums by name, sequences as arrays. Used by
// cohelm-topic and the recorder. from_json allocates sequence buffers with dds_alloc, so a
// sample filled by it must live in an Owned<T> (or be freed with dds_sample_free).
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "msgs_reflect.hpp"

namespace cohelm::dds {

template <class T>
concept Reflected = requires {
  msgs::Reflect<T>::type_name;
};
template <class E>
concept ReflectedEnum = std::is_enum_v<E> && requires {
  msgs::EnumInfo<E>::names;
};
template <class S>
concept DdsSequence = requires(S s) {
  s._buffer;
  s._length;
  s._maximum;
  s._release;
};

class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class T>
nlohmann::ordered_json to_json(const T& v);

namespace detail {

template <class F>
nlohmann::ordered_json field_to_json(const F& f) {
  if constexpr (std::is_same_v<F, bool>) {
    return f;
  } else if constexpr (ReflectedEnum<F>) {
    const auto& names = msgs::EnumInfo<F>::names;
    const auto i = static_cast<std::size_t>(f);
    return i < names.size() ? nlohmann::ordered_json(std::string(names[i]))
                            : nlohmann::ordered_json(static_cast<int64_t>(f));
  } else if constexpr (std::is_arithmetic_v<F>) {
    if constexpr (std::is_floating_point_v<F>) {
      // JSON has no NaN or infinity; keep them visible as strings rather than null.
      if (!std::isfinite(f)) return std::isnan(f) ? "nan" : (f > 0 ? "inf" : "-inf");
    }
    return f;
  } else if constexpr (std::is_array_v<F> && std::is_same_v<std::remove_extent_t<F>, char>) {
    return std::string(f, strnlen(f, std::extent_v<F>));
  } else if constexpr (DdsSequence<F>) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (uint32_t i = 0; i < f._length; ++i) a.push_back(field_to_json(f._buffer[i]));
    return a;
  } else {
    return to_json(f);
  }
}

template <class F>
void field_from_json(const nlohmann::ordered_json& j, F& f, const std::string& where);

template <class T>
void object_from_json(const nlohmann::ordered_json& j, T& v, const std::string& where) {
  if (!j.is_object()) throw JsonError(where + ": expected an object");
  std::size_t known = 0;
  msgs::Reflect<T>::fields(v, [&](const char* name, auto& field) {
    auto it = j.find(name);
    if (it == j.end()) return;
    ++known;
    field_from_json(*it, field, where.empty() ? std::string(name) : where + "." + name);
  });
  if (known != j.size()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool found = false;
      msgs::Reflect<T>::fields(v, [&](const char* name, auto&) { found = found || it.key() == name; });
      if (!found)
        throw JsonError((where.empty() ? "" : where + ".") + it.key() + ": no such field in " +
                        std::string(msgs::Reflect<T>::type_name));
    }
  }
}

template <class F>
void field_from_json(const nlohmann::ordered_json& j, F& f, const std::string& where) {
  if constexpr (std::is_same_v<F, bool>) {
    if (!j.is_boolean()) throw JsonError(where + ": expected true or false");
    f = j.get<bool>();
  } else if constexpr (ReflectedEnum<F>) {
    const auto& names = msgs::EnumInfo<F>::names;
    if (j.is_string()) {
      const std::string s = j.get<std::string>();
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == s) {
          f = static_cast<F>(i);
          return;
        }
      }
      throw JsonError(where + ": '" + s + "' is not a value of " + std::string(msgs::EnumInfo<F>::type_name));
    }
    if (j.is_number_integer() && j.get<int64_t>() >= 0 &&
        static_cast<std::size_t>(j.get<int64_t>()) < names.size()) {
      f = static_cast<F>(j.get<int64_t>());
      return;
    }
    throw JsonError(where + ": expected a name of " + std::string(msgs::EnumInfo<F>::type_name));
  } else if constexpr (std::is_floating_point_v<F>) {
    if (j.is_number()) {
      f = j.get<F>();
    } else if (j.is_string() && (j == "nan" || j == "inf" || j == "-inf")) {
      const std::string s = j.get<std::string>();
      f = s == "nan"
              ? std::numeric_limits<F>::quiet_NaN()
              : (s == "inf" ? std::numeric_limits<F>::infinity() : -std::numeric_limits<F>::infinity());
    } else {
      throw JsonError(where + ": expected a number");
    }
  } else if constexpr (std::is_integral_v<F>) {
    if (!j.is_number_integer()) throw JsonError(where + ": expected an integer");
    if constexpr (std::is_signed_v<F>) {
      const int64_t x = j.get<int64_t>();
      if (x < std::numeric_limits<F>::min() || x > std::numeric_limits<F>::max())
        throw JsonError(where + ": integer out of range");
      f = static_cast<F>(x);
    } else {
      if (j.is_number_unsigned() || j.get<int64_t>() >= 0) {
        const uint64_t x = j.get<uint64_t>();
        if (x > std::numeric_limits<F>::max()) throw JsonError(where + ": integer out of range");
        f = static_cast<F>(x);
      } else {
        throw JsonError(where + ": expected a non-negative integer");
      }
    }
  } else if constexpr (std::is_array_v<F> && std::is_same_v<std::remove_extent_t<F>, char>) {
    if (!j.is_string()) throw JsonError(where + ": expected a string");
    const std::string s = j.get<std::string>();
    if (s.size() >= std::extent_v<F>)
      throw JsonError(where + ": string longer than " + std::to_string(std::extent_v<F> - 1));
    std::memset(f, 0, std::extent_v<F>);
    std::memcpy(f, s.data(), s.size());
  } else if constexpr (DdsSequence<F>) {
    using El = std::remove_pointer_t<decltype(f._buffer)>;
    if (!j.is_array()) throw JsonError(where + ": expected an array");
    if (f._release && f._buffer != nullptr) dds_free(f._buffer);
    f._buffer = nullptr;
    f._length = f._maximum = 0;
    const auto n = static_cast<uint32_t>(j.size());
    if (n > 0) {
      f._buffer = static_cast<El*>(dds_alloc(sizeof(El) * n));
      std::memset(static_cast<void*>(f._buffer), 0, sizeof(El) * n);
      f._release = true;
      f._maximum = n;
      f._length = n;
      for (uint32_t i = 0; i < n; ++i)
        field_from_json(j[i], f._buffer[i], where + "[" + std::to_string(i) + "]");
    }
  } else {
    object_from_json(j, f, where);
  }
}

}  // namespace detail

/// Every field of v as a JSON object.
template <class T>
nlohmann::ordered_json to_json(const T& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  msgs::Reflect<T>::fields(v, [&](const char* name, const auto& f) { j[name] = detail::field_to_json(f); });
  return j;
}

/// Fills v from a JSON object; absent fields keep their value, unknown fields and type
/// mismatches throw JsonError naming the field.
template <class T>
void from_json(const nlohmann::ordered_json& j, T& v) {
  detail::object_from_json(j, v, "");
}

/// True when every floating-point field (recursively) is finite.
template <class T>
bool all_finite(const T& v);

namespace detail {
template <class F>
bool field_finite(const F& f) {
  if constexpr (std::is_floating_point_v<F>) {
    return std::isfinite(f);
  } else if constexpr (DdsSequence<F>) {
    for (uint32_t i = 0; i < f._length; ++i)
      if (!field_finite(f._buffer[i])) return false;
    return true;
  } else if constexpr (Reflected<F>) {
    return all_finite(f);
  } else {
    return true;
  }
}
}  // namespace detail

template <class T>
bool all_finite(const T& v) {
  bool fin = true;
  msgs::Reflect<T>::fields(v, [&](const char*, const auto& f) { fin = fin && detail::field_finite(f); });
  return fin;
}

}  // namespace cohelm::dds
