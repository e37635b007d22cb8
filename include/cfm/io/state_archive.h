// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The state a run carries from step to step, as named items (issue 11, item 5:
// checkpoint and restart). One function per owner lists its mutable members
// (`void checkpoint(StateArchive &)`), used both to save and to load, as
// boost::serialization's serialize(): what is saved is what is loaded, in the
// same order, with no second list to fall out of step. Items are bytes with
// their element type, so that a restart is bitwise: no value goes through text.
//
// Each item also says how it is spread over the MPI ranks (Spread), so that a
// checkpoint can be continued on another rank count (io::read_checkpoint maps it
// onto the new ranks before anything is loaded): per entity of an index (nodes,
// interface points: the rows go to whichever new rank holds the entity), equal on
// every rank, rank 0's, or a rank's share of a sum. An item that is only its
// rank's own (a contact list numbered by the rank) is not carried; its owner
// rebuilds it when remapped() says so.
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
    /// How an item is spread over the ranks (what a restart on another rank
    /// count does with it; on as many ranks each rank loads its own bytes).
    enum class Spread : std::uint8_t
    {
      own,  ///< this rank's alone: not carried to another rank count (loading it fails there)
      rebuilt, ///< own, and derived or set again before use: left as built there
      same, ///< equal on every rank (checked when written)
      root, ///< rank 0's counts, the others' are unused: every new rank gets it
      sum,  ///< (f64) each rank's share of a sum: the new rank 0 gets the total, the others 0
      keyed ///< per entity of an index, owned entities first: each new rank its entities' rows
    };
    /// Where entity e's component c sits in a keyed vector of n entities.
    enum class Layout : std::uint8_t
    {
      interleaved, ///< at e k + c (k components per entity)
      by_component ///< at c n + e
    };
    struct Tag
    {
      Spread      spread = Spread::own;
      std::string index; ///< keyed: the index's name
      Layout      layout = Layout::interleaved;
    };
    static Tag own() { return {}; }
    static Tag rebuilt() { return {Spread::rebuilt, {}, Layout::interleaved}; }
    static Tag same() { return {Spread::same, {}, Layout::interleaved}; }
    static Tag root() { return {Spread::root, {}, Layout::interleaved}; }
    static Tag sum() { return {Spread::sum, {}, Layout::interleaved}; }
    static Tag per(const std::string &index, const Layout layout = Layout::interleaved)
    {
      return {Spread::keyed, index, layout};
    }

    struct Item
    {
      Type                      type = Type::bytes;
      std::size_t               element_bytes = 1;
      std::vector<unsigned char> data;
      Tag                       tag;
      /// keyed: values per entity (0: this rank holds none of the index's entities)
      std::uint64_t             components = 0;
    };
    /// The entities a keyed item is indexed by: their keys (the same entity has the
    /// same key on any rank count), this rank's owned ones first.
    struct Index
    {
      std::vector<std::uint64_t> keys;
      std::size_t                owned = 0;
    };

    explicit StateArchive(Mode mode)
      : mode(mode)
    {}
    /// An archive to load from these items; `remapped`: they were written on
    /// another rank count and mapped onto this one (io::read_checkpoint).
    explicit StateArchive(std::map<std::string, Item> items, const bool remapped = false)
      : mode(Mode::load)
      , stored(std::move(items))
      , is_remapped(remapped)
    {}
    bool saving() const { return mode == Mode::save; }
    /// Loading a checkpoint written on another rank count: items spread `own`
    /// are not there, and their owners rebuild what they held.
    bool remapped() const { return is_remapped; }

    /// Declares an index for keyed items (saved with them: the keys of every
    /// rank's entities). The run declares the model's (io/checkpoint_file.h).
    void index(const std::string &name, const Index &entities)
    {
      if (!saving())
        return;
      indices[name] = entities;
    }
    const std::map<std::string, Index> &declared_indices() const { return indices; }

    /// A trivially copyable value (a scalar, an array of scalars, a plain struct).
    template <typename T>
    void value(const std::string &name, T &x, const Tag &tag = same())
    {
      static_assert(std::is_trivially_copyable_v<T>);
      if (skipped(tag))
        return;
      transfer(name, type_of<T>(), sizeof(T), &x, 1, false, tag);
    }
    /// A vector of trivially copyable values; loading resizes it.
    template <typename T>
    void vector(const std::string &name, std::vector<T> &x, const Tag &tag = own())
    {
      static_assert(std::is_trivially_copyable_v<T>);
      if (skipped(tag))
        return;
      if (saving())
        transfer(name, type_of<T>(), sizeof(T), x.data(), x.size(), true, tag);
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
    void nested(const std::string &name, std::vector<std::vector<T>> &x, const Tag &tag = own())
    {
      if (skipped(tag))
        return;
      std::vector<std::uint64_t> lengths;
      std::vector<T>             flat;
      if (saving())
        for (const auto &inner : x)
          {
            lengths.push_back(inner.size());
            flat.insert(flat.end(), inner.begin(), inner.end());
          }
      vector(name + "/lengths", lengths, tag);
      vector(name + "/values", flat, tag);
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
    void text(const std::string &name, std::string &s, const Tag &tag = same())
    {
      std::vector<char> chars(s.begin(), s.end());
      vector(name, chars, tag);
      if (!saving())
        s.assign(chars.begin(), chars.end());
    }

    /// Prefixes the names of the items that follow (nested owners: "solver/contact/").
    void enter(const std::string &prefix) { prefixes.push_back(prefixes.empty() ? prefix + "/" : prefixes.back() + prefix + "/"); }
    void leave() { prefixes.pop_back(); }

    const std::map<std::string, Item> &items() const { return stored; }
    std::map<std::string, Item>       &items() { return stored; }

  private:
    bool skipped(const Tag &tag) const { return is_remapped && tag.spread == Spread::rebuilt; }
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
        throw std::runtime_error(
          "the checkpoint has no item '" + full(name) +
          (is_remapped ? "': it is numbered by the ranks that wrote it, and restarting on "
                         "another rank count does not carry it yet; restart on as many ranks" :
                         "' (written by another version of cfm or another scene?)"));
      if (it->second.type != type || it->second.element_bytes != element_bytes ||
          it->second.data.size() % element_bytes != 0)
        throw std::runtime_error("checkpoint item '" + full(name) + "' has another type");
      return it->second;
    }
    void transfer(const std::string &name, Type type, std::size_t element_bytes, void *data,
                  std::size_t count, bool any_count, const Tag &tag)
    {
      if (saving())
        {
          Item &item         = stored[full(name)];
          item.type          = type;
          item.element_bytes = element_bytes;
          item.tag           = tag;
          const auto *bytes  = static_cast<const unsigned char *>(data);
          item.data.assign(bytes, bytes + count * element_bytes);
          if (tag.spread == Spread::sum && type != Type::f64)
            throw std::logic_error("checkpoint item '" + full(name) + "': a sum must hold doubles");
          if (tag.spread == Spread::keyed)
            {
              const auto index = indices.find(tag.index);
              if (index == indices.end())
                throw std::logic_error("checkpoint item '" + full(name) + "': no index '" + tag.index + "'");
              const std::size_t n = index->second.keys.size();
              if (n == 0 ? count != 0 : count % n != 0)
                throw std::logic_error("checkpoint item '" + full(name) + "': " + std::to_string(count) +
                                       " values for " + std::to_string(n) + " entities of '" + tag.index + "'");
              item.components = n == 0 ? 0 : count / n;
            }
          return;
        }
      const Item &item = find(name, type, element_bytes);
      if (!any_count && item.data.size() != count * element_bytes)
        throw std::runtime_error("checkpoint item '" + full(name) + "' has another size");
      if (!item.data.empty())
        std::memcpy(data, item.data.data(), item.data.size());
    }

    Mode                         mode;
    std::map<std::string, Item>  stored;
    std::vector<std::string>     prefixes;
    std::map<std::string, Index> indices;
    bool                         is_remapped = false;
  };
} // namespace cfm::io
