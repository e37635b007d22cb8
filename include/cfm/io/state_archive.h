// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The state a run carries from step to step, as named items (issue 11, item 5:
// checkpoint and restart). One function per owner lists its mutable members
// (`void checkpoint(StateArchive &)`), used both to save and to load, as
// boost::serialization's serialize(): what is saved is what is loaded, in the
// same order, with no second list to fall out of step. Items are bytes with
// their element type, so that a restart is bitwise: no value goes through text.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cfm::io
{
  class StateArchive
  {
  public:
    enum class Mode
    {
      save,
      load
    };
    /// The element types an item can hold (HDF5 writes them as native types).
    enum class Type : std::uint8_t
    {
      bytes,
      f64,
      i32,
      u32,
      u64
    };
    struct Item
    {
      Type                      type = Type::bytes;
      std::size_t               element_bytes = 1;
      std::vector<unsigned char> data;
    };

    explicit StateArchive(Mode mode)
      : mode(mode)
    {}
    /// An archive to load from these items.
    explicit StateArchive(std::map<std::string, Item> items)
      : mode(Mode::load)
      , stored(std::move(items))
    {}
    bool saving() const { return mode == Mode::save; }

    /// A trivially copyable value (a scalar, an array of scalars, a plain struct).
    template <typename T>
    void value(const std::string &name, T &x)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      transfer(name, type_of<T>(), sizeof(T), &x, 1, false);
    }
    /// A vector of trivially copyable values; loading resizes it.
    template <typename T>
    void vector(const std::string &name, std::vector<T> &x)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      if (saving())
        transfer(name, type_of<T>(), sizeof(T), x.data(), x.size(), true);
      else
        {
          const Item &item = find(name, type_of<T>(), sizeof(T));
          x.resize(item.data.size() / sizeof(T));
          if (!x.empty())
            std::memcpy(x.data(), item.data.data(), item.data.size());
        }
    }
    /// A vector of vectors (lengths, then the values end to end).
    template <typename T>
    void nested(const std::string &name, std::vector<std::vector<T>> &x)
    {
      std::vector<std::uint64_t> lengths;
      std::vector<T>             flat;
      if (saving())
        for (const auto &inner : x)
          {
            lengths.push_back(inner.size());
            flat.insert(flat.end(), inner.begin(), inner.end());
          }
      vector(name + "/lengths", lengths);
      vector(name + "/values", flat);
      if (!saving())
        {
          x.assign(lengths.size(), {});
          std::size_t at = 0;
          for (std::size_t i = 0; i < lengths.size(); ++i)
            {
              if (at + lengths[i] > flat.size())
                throw std::runtime_error("checkpoint item '" + name + "' is inconsistent");
              x[i].assign(flat.begin() + std::ptrdiff_t(at), flat.begin() + std::ptrdiff_t(at + lengths[i]));
              at += lengths[i];
            }
        }
    }
    /// A string.
    void text(const std::string &name, std::string &s)
    {
      std::vector<char> chars(s.begin(), s.end());
      vector(name, chars);
      if (!saving())
        s.assign(chars.begin(), chars.end());
    }

    /// Prefixes the names of the items that follow (nested owners: "solver/contact/").
    void enter(const std::string &prefix) { prefixes.push_back(prefixes.empty() ? prefix + "/" : prefixes.back() + prefix + "/"); }
    void leave() { prefixes.pop_back(); }

    const std::map<std::string, Item> &items() const { return stored; }
    std::map<std::string, Item>       &items() { return stored; }

  private:
    template <typename T>
    static constexpr Type type_of()
    {
      if constexpr (std::is_same_v<T, double>)
        return Type::f64;
      else if constexpr (std::is_same_v<T, std::int32_t>)
        return Type::i32;
      else if constexpr (std::is_same_v<T, std::uint32_t>)
        return Type::u32;
      else if constexpr (std::is_same_v<T, std::uint64_t> ||
                         (std::is_same_v<T, std::size_t> && sizeof(std::size_t) == 8))
        return Type::u64;
      else
        return Type::bytes;
    }
    std::string full(const std::string &name) const
    {
      return prefixes.empty() ? name : prefixes.back() + name;
    }
    const Item &find(const std::string &name, Type type, std::size_t element_bytes) const
    {
      const auto it = stored.find(full(name));
      if (it == stored.end())
        throw std::runtime_error("the checkpoint has no item '" + full(name) +
                                 "' (written by another version of cfm or another scene?)");
      if (it->second.type != type || it->second.element_bytes != element_bytes ||
          it->second.data.size() % element_bytes != 0)
        throw std::runtime_error("checkpoint item '" + full(name) + "' has another type");
      return it->second;
    }
    void transfer(const std::string &name, Type type, std::size_t element_bytes, void *data,
                  std::size_t count, bool any_count)
    {
      if (saving())
        {
          Item &item         = stored[full(name)];
          item.type          = type;
          item.element_bytes = element_bytes;
          const auto *bytes  = static_cast<const unsigned char *>(data);
          item.data.assign(bytes, bytes + count * element_bytes);
          return;
        }
      const Item &item = find(name, type, element_bytes);
      if (!any_count && item.data.size() != count * element_bytes)
        throw std::runtime_error("checkpoint item '" + full(name) + "' has another size");
      if (!item.data.empty())
        std::memcpy(data, item.data.data(), item.data.size());
    }

    Mode                        mode;
    std::map<std::string, Item> stored;
    std::vector<std::string>    prefixes;
  };
} // namespace cfm::io
