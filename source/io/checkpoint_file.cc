// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Checkpoints in parallel HDF5 (issue 11, item 5): every rank's StateArchive in
// one file, an item per dataset (its element type native, the ranks' values end
// to end), the ranks' offsets, the element size and how the item is spread over
// the ranks as attributes; each index's keys (the model's nodes, points, ...) per
// rank beside them. The same rank count reads back exactly its own values: a
// restart is bitwise. Another rank count maps the items onto the new ranks
// (remap below): no rank reads more than its share of the old ranks' data.
#include "hdf5_support.h"

#include <cfm/dynamics/parallel.h>
#include <cfm/io/checkpoint_file.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace cfm::io
{
  using namespace hdf5;

  namespace
  {
    hid_t native(const StateArchive::Type type)
    {
      switch (type)
        {
          case StateArchive::Type::f64:
            return H5T_NATIVE_DOUBLE;
          case StateArchive::Type::i32:
            return H5T_NATIVE_INT32;
          case StateArchive::Type::u32:
            return H5T_NATIVE_UINT32;
          case StateArchive::Type::u64:
            return H5T_NATIVE_UINT64;
          default:
            return H5T_NATIVE_UINT8;
        }
    }
    /// Bytes of one value of the dataset's type (1 for raw bytes).
    std::size_t unit(const StateArchive::Type type)
    {
      return type == StateArchive::Type::bytes ? 1 : H5Tget_size(native(type));
    }

    void write_attribute(hid_t object, const char *name, const std::vector<std::uint64_t> &values)
    {
      const hsize_t n = values.size();
      Handle        space(H5Screate_simple(1, &n, nullptr), H5Sclose, "attribute space");
      Handle        attribute(H5Acreate2(object, name, H5T_NATIVE_UINT64, space, H5P_DEFAULT, H5P_DEFAULT),
                              H5Aclose, std::string("attribute ") + name);
      check(H5Awrite(attribute, H5T_NATIVE_UINT64, values.data()), std::string("attribute ") + name);
    }
    void write_text_attribute(hid_t object, const char *name, const std::string &text)
    {
      std::vector<std::uint64_t> chars(text.begin(), text.end());
      write_attribute(object, name, chars);
    }
    std::vector<std::uint64_t> read_attribute(hid_t object, const char *name)
    {
      Handle  attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, std::string("attribute ") + name);
      Handle  space(H5Aget_space(attribute), H5Sclose, "attribute space");
      const auto n = H5Sget_simple_extent_npoints(space);
      std::vector<std::uint64_t> values(std::size_t(std::max<hssize_t>(n, 0)));
      check(H5Aread(attribute, H5T_NATIVE_UINT64, values.data()), std::string("attribute ") + name);
      return values;
    }
    std::string read_text_attribute(hid_t object, const char *name)
    {
      std::string text;
      for (const auto c : read_attribute(object, name))
        text += char(c);
      return text;
    }

    /// An index's keys as an item (written beside the items that use it).
    std::string index_item(const std::string &index) { return "index/" + index + "/keys"; }
    constexpr const char *index_prefix = "index/";

    std::uint64_t fnv(std::uint64_t h, const unsigned char *b, const std::size_t n)
    {
      for (std::size_t i = 0; i < n; ++i)
        h = (h ^ b[i]) * 1099511628211ull;
      return h;
    }
    /// splitmix64: spreads keys evenly over the ranks that look them up.
    std::uint64_t scramble(std::uint64_t x)
    {
      x += 0x9e3779b97f4a7c15ull;
      x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
      x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
      return x ^ (x >> 31);
    }

    /// A checkpoint written on R ranks, read on M others. Old rank r's data is
    /// read by new rank r mod M (an old rank's part fitted one process, so it
    /// fits again). Per index, the entities find their rows through a directory:
    /// the rank a key's hash names hears from the reader that has the key and
    /// from every new rank that needs it, and tells the reader whom to send which
    /// row; each item's rows then go straight from the readers to their new ranks
    /// (the owner's row for a ghost too).
    class Remap
    {
    public:
      Remap(const std::string &file, hid_t h5, MPI_Comm comm, int written_on,
            const std::map<std::string, StateArchive::Index> &indices)
        : file(file)
        , h5(h5)
        , comm(comm)
        , old_ranks(written_on)
        , indices(indices)
      {
        MPI_Comm_rank(comm, &rank);
        MPI_Comm_size(comm, &ranks);
        for (int r = rank; r < old_ranks; r += ranks)
          mine.push_back(r);
      }

      /// The item in dataset `name` for this rank; false: not carried (own).
      bool item(const std::string &name, StateArchive::Item &item)
      {
        Handle     set(H5Dopen2(h5, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name + " in " + file);
        const auto offsets = read_attribute(set, "rank_offsets");
        item.type          = StateArchive::Type(read_attribute(set, "type").at(0));
        item.element_bytes = read_attribute(set, "element_bytes").at(0);
        item.tag.spread    = StateArchive::Spread(read_attribute(set, "spread").at(0));
        item.tag.layout    = StateArchive::Layout(read_attribute(set, "layout").at(0));
        item.components    = read_attribute(set, "components").at(0);
        if (offsets.size() != std::size_t(old_ranks) + 1)
          throw std::runtime_error(file + ": item " + name + " has no offsets for " +
                                   std::to_string(old_ranks) + " ranks");
        using S = StateArchive::Spread;
        const std::size_t unit_bytes = unit(item.type);
        // (A failure of this rank alone is kept in `error` and the collective
        // steps go on, so that no rank waits for another: read_checkpoint
        // agrees on the errors after each item.)
        auto read_of = [&](const int r) {
          std::vector<unsigned char> bytes;
          try
            {
              bytes.resize((offsets[r + 1] - offsets[r]) * unit_bytes);
              read_range(set, offsets[r], offsets[r + 1] - offsets[r], item.type, bytes.data(), name);
            }
          catch (const std::exception &e)
            {
              fail(e.what());
            }
          return bytes;
        };
        switch (item.tag.spread)
          {
            case S::own:
            case S::rebuilt:
              return false;
            case S::same:
              if (read_attribute(set, "ranks_differ").at(0))
                throw std::runtime_error(file + ": item " + name + " differed between the ranks that "
                                         "wrote it (a cfm defect: it is marked equal on every rank); "
                                         "restart on as many ranks");
              [[fallthrough]];
            case S::root:
              item.data = read_of(0);
              return true;
            case S::sum:
              {
                const std::size_t n = (offsets[1] - offsets[0]) * unit_bytes / sizeof(double);
                std::vector<double> total(n, 0.0);
                if (rank == 0)
                  for (int r = 0; r < old_ranks; ++r)
                    {
                      if ((offsets[r + 1] - offsets[r]) * unit_bytes != n * sizeof(double))
                        {
                          fail(file + ": item " + name + " has other lengths on the ranks");
                          break;
                        }
                      const auto bytes = read_of(r);
                      for (std::size_t i = 0; i < n; ++i)
                        {
                          double x;
                          std::memcpy(&x, bytes.data() + i * sizeof(double), sizeof x);
                          total[i] += x;
                        }
                    }
                item.data.resize(n * sizeof(double));
                std::memcpy(item.data.data(), total.data(), item.data.size());
                return true;
              }
            case S::keyed:
              break;
          }
        item.tag.index = read_text_attribute(set, "index");
        const Plan       &plan = plan_of(item.tag.index);
        const std::size_t k    = item.components;
        const std::size_t row  = k * item.element_bytes; // bytes per entity
        // This reader's owned rows, in slot order (interleaved).
        std::vector<unsigned char> rows;
        try
          {
            rows.resize(plan.slots * row);
          }
        catch (const std::exception &e)
          {
            fail(e.what());
          }
        for (std::size_t i = 0; i < mine.size() && row > 0; ++i)
          {
            const int         r       = mine[i];
            const auto        bytes   = read_of(r);
            const std::size_t n_local = bytes.size() / row, owned = plan.owned_of[i];
            if (bytes.size() != n_local * row || owned > n_local || rows.size() != plan.slots * row)
              {
                fail(file + ": item " + name + " does not fit its index '" + item.tag.index +
                     "' on rank " + std::to_string(r));
                continue;
              }
            for (std::size_t e = 0; e < owned; ++e)
              for (std::size_t c = 0; c < k; ++c)
                {
                  const std::size_t from = item.tag.layout == StateArchive::Layout::interleaved ?
                                             e * k + c : c * n_local + e;
                  std::memcpy(&rows[(plan.slot_base[i] + e) * row + c * item.element_bytes],
                              &bytes[from * item.element_bytes], item.element_bytes);
                }
          }
        // To the new ranks: (position, row) records.
        const std::size_t            record = sizeof(std::uint64_t) + row;
        std::vector<std::vector<unsigned char>> out(static_cast<std::size_t>(ranks));
        for (int p = 0; p < ranks && row > 0; ++p)
          for (const auto &[slot, position] : plan.send[p])
            {
              auto &o = out[p];
              o.resize(o.size() + record);
              std::memcpy(&o[o.size() - record], &position, sizeof position);
              std::memcpy(&o[o.size() - row], &rows[slot * row], row);
            }
        const auto        in = dynamics::exchange_records(out, nullptr, comm);
        const std::size_t n  = indices.at(item.tag.index).keys.size();
        item.data.assign(n * row, 0);
        if (row > 0 && in.size() != n * record)
          {
            fail(file + ": item " + name + ": " + std::to_string(in.size() / record) + " rows for " +
                 std::to_string(n) + " entities");
            return true;
          }
        for (std::size_t at = 0; row > 0 && at < in.size(); at += record)
          {
            std::uint64_t e;
            std::memcpy(&e, &in[at], sizeof e);
            if (e >= n)
              {
                fail(file + ": item " + name + ": a row for entity " + std::to_string(e) + " of " + std::to_string(n));
                return true;
              }
            for (std::size_t c = 0; c < k; ++c)
              {
                const std::size_t to = item.tag.layout == StateArchive::Layout::interleaved ? e * k + c : c * n + e;
                std::memcpy(&item.data[to * item.element_bytes], &in[at + sizeof e + c * item.element_bytes],
                            item.element_bytes);
              }
          }
        return true;
      }

      /// This rank's first failure since the last call (empty: none).
      std::string take_error() { return std::exchange(error, std::string()); }

    private:
      void fail(const std::string &what)
      {
        if (error.empty())
          error = what;
      }
      struct Plan
      {
        std::size_t                slots = 0;        ///< owned entities this reader read
        std::vector<std::size_t>   owned_of, slot_base; ///< per old rank read here
        /// per new rank: (slot here, its position there)
        std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> send;
      };

      void read_range(hid_t set, hsize_t start, hsize_t count, StateArchive::Type type, void *data,
                      const std::string &name)
      {
        Handle       space(H5Dget_space(set), H5Sclose, "space of " + name);
        const Handle memory = select_rows(space, start, count, 1, false, name);
        if (count > 0)
          check(H5Dread(set, native(type), memory, space, H5P_DEFAULT, data), "reading " + name + " from " + file);
      }

      const Plan &plan_of(const std::string &index)
      {
        if (const auto it = plans.find(index); it != plans.end())
          return it->second;
        const auto wanted = indices.find(index);
        if (wanted == indices.end())
          throw std::runtime_error(file + " holds state per '" + index + "', which this run does not number");
        const std::string name = index_item(index);
        Handle            set(H5Dopen2(h5, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name + " in " + file);
        const auto        offsets = read_attribute(set, "rank_offsets");
        const auto        owned   = read_attribute(set, "owned");
        if (offsets.size() != std::size_t(old_ranks) + 1 || owned.size() != std::size_t(old_ranks))
          throw std::runtime_error(file + ": index " + index + " is inconsistent");
        Plan plan;
        plan.send.resize(std::size_t(ranks));
        // 1. The keys this reader holds, and the keys this rank needs, to their
        //    directory ranks.
        std::vector<std::vector<std::uint64_t>> to_directory(static_cast<std::size_t>(ranks)), asks(static_cast<std::size_t>(ranks));
        for (const int r : mine)
          {
            std::vector<std::uint64_t> keys;
            try
              {
                keys.resize(owned[r]);
                read_range(set, offsets[r], owned[r], StateArchive::Type::u64, keys.data(), name);
              }
            catch (const std::exception &e)
              {
                fail(e.what());
                keys.clear(); // (the rows then read none of it)
              }
            plan.owned_of.push_back(keys.size());
            plan.slot_base.push_back(plan.slots);
            for (std::size_t e = 0; e < keys.size(); ++e)
              {
                auto &o = to_directory[scramble(keys[e]) % std::uint64_t(ranks)];
                o.insert(o.end(), {keys[e], std::uint64_t(plan.slots + e)});
              }
            plan.slots += keys.size();
          }
        const auto &needed = wanted->second.keys;
        for (std::size_t e = 0; e < needed.size(); ++e)
          {
            auto &o = asks[scramble(needed[e]) % std::uint64_t(ranks)];
            o.insert(o.end(), {needed[e], std::uint64_t(e)});
          }
        std::vector<int> held_from, asked_from; // per value, its source
        const auto       held  = dynamics::exchange_records(to_directory, &held_from, comm);
        const auto       asked = dynamics::exchange_records(asks, &asked_from, comm);
        // 2. The directory: whom each reader sends which row.
        std::unordered_map<std::uint64_t, std::pair<int, std::uint64_t>> where; // key -> reader, slot
        std::uint64_t problems[2] = {0, 0};                                      // unknown, twice
        for (std::size_t at = 0; at + 1 < held.size(); at += 2)
          if (!where.emplace(held[at], std::make_pair(held_from[at], held[at + 1])).second)
            ++problems[1];
        std::vector<std::vector<std::uint64_t>> orders(static_cast<std::size_t>(ranks));
        for (std::size_t at = 0; at + 1 < asked.size(); at += 2)
          {
            const auto it = where.find(asked[at]);
            if (it == where.end())
              {
                ++problems[0];
                continue;
              }
            auto &o = orders[std::size_t(it->second.first)];
            o.insert(o.end(), {it->second.second, std::uint64_t(asked_from[at]), asked[at + 1]});
          }
        MPI_Allreduce(MPI_IN_PLACE, problems, 2, MPI_UINT64_T, MPI_SUM, comm);
        if (problems[0] || problems[1])
          throw std::runtime_error(
            file + " does not hold this model's " + index + "s: " + std::to_string(problems[0]) +
            " of them have no state there" +
            (problems[1] ? ", " + std::to_string(problems[1]) + " are there twice" : std::string()) +
            " (written for another mesh or model?)");
        // 3. The orders to the readers.
        const auto order = dynamics::exchange_records(orders, nullptr, comm);
        for (std::size_t at = 0; at + 2 < order.size(); at += 3)
          plan.send[std::size_t(order[at + 1])].emplace_back(order[at], order[at + 2]);
        return plans.emplace(index, std::move(plan)).first->second;
      }

      std::string                                         file;
      hid_t                                               h5;
      MPI_Comm                                            comm;
      int                                                 rank = 0, ranks = 1, old_ranks = 1;
      const std::map<std::string, StateArchive::Index>   &indices;
      std::vector<int>                                    mine; ///< old ranks read here
      std::map<std::string, Plan>                         plans;
      std::string                                         error;
    };
  } // namespace

  void write_checkpoint(const std::string &file, const StateArchive &archive, MPI_Comm comm)
  {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    // The items, and each declared index's keys as one more (its owned count
    // per rank as an attribute).
    std::map<std::string, StateArchive::Item> indices;
    for (const auto &[index, entities] : archive.declared_indices())
      {
        StateArchive::Item keys;
        keys.type          = StateArchive::Type::u64;
        keys.element_bytes = sizeof(std::uint64_t);
        keys.data.resize(entities.keys.size() * sizeof(std::uint64_t));
        if (!entities.keys.empty())
          std::memcpy(keys.data.data(), entities.keys.data(), keys.data.size());
        keys.components = entities.owned; // (here: the owned count)
        indices.emplace(index_item(index), std::move(keys));
      }
    std::vector<std::pair<std::string, const StateArchive::Item *>> items;
    for (const auto &[name, item] : archive.items())
      {
        if (name.rfind(index_prefix, 0) == 0)
          throw std::logic_error("checkpoint item '" + name + "': 'index/' names the indices");
        items.emplace_back(name, &item);
      }
    for (const auto &[name, item] : indices)
      items.emplace_back(name, &item);
    // Every rank must hold the same items (names, types, spreads): their count
    // and a checksum of those, agreed.
    {
      std::uint64_t digest[2] = {items.size(), 1469598103934665603ull};
      for (const auto &[name, item] : items)
        {
          const std::string id = name + char(item->type) + char(item->element_bytes) +
                                 char(item->tag.spread) + char(item->tag.layout) + item->tag.index;
          digest[1] = fnv(digest[1], reinterpret_cast<const unsigned char *>(id.data()), id.size());
        }
      std::uint64_t lowest[2], highest[2];
      MPI_Allreduce(digest, lowest, 2, MPI_UINT64_T, MPI_MIN, comm);
      MPI_Allreduce(digest, highest, 2, MPI_UINT64_T, MPI_MAX, comm);
      if (lowest[0] != highest[0] || lowest[1] != highest[1])
        throw std::runtime_error("writing " + file + ": the ranks hold different state items");
    }
    // Each item's length on every rank, in values of its type; the components
    // of keyed items (a rank without entities knows none); and whether the
    // items meant to be equal on every rank are (their bytes' digests).
    std::vector<std::uint64_t> mine, components, lowest, highest;
    double                     bytes = 0;
    for (const auto &[name, item] : items)
      {
        mine.push_back(item->data.size() / unit(item->type));
        components.push_back(item->tag.spread == StateArchive::Spread::keyed ? item->components : 0);
        lowest.push_back(item->tag.spread != StateArchive::Spread::same ? 0 :
                           fnv(1469598103934665603ull, item->data.data(), item->data.size()));
        bytes += double(item->data.size());
      }
    highest = lowest;
    std::vector<std::uint64_t> all(mine.size() * std::size_t(ranks));
    MPI_Allgather(mine.data(), int(mine.size()), MPI_UINT64_T, all.data(), int(mine.size()),
                  MPI_UINT64_T, comm);
    MPI_Allreduce(MPI_IN_PLACE, components.data(), int(components.size()), MPI_UINT64_T, MPI_MAX, comm);
    MPI_Allreduce(MPI_IN_PLACE, lowest.data(), int(lowest.size()), MPI_UINT64_T, MPI_MIN, comm);
    MPI_Allreduce(MPI_IN_PLACE, highest.data(), int(highest.size()), MPI_UINT64_T, MPI_MAX, comm);
    // The indices' owned counts per rank.
    std::vector<std::uint64_t> owned_mine;
    for (const auto &[name, item] : indices)
      owned_mine.push_back(item.components);
    std::vector<std::uint64_t> owned_all(owned_mine.size() * std::size_t(ranks));
    MPI_Allgather(owned_mine.data(), int(owned_mine.size()), MPI_UINT64_T, owned_all.data(),
                  int(owned_mine.size()), MPI_UINT64_T, comm);
    const std::string partial = file + ".part";
    ensure_room(partial, bytes, comm);

    {
      Handle       h5       = open_parallel(partial, true, comm);
      const Handle transfer = collective_transfer();
      Handle links(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "link list");
      check(H5Pset_create_intermediate_group(links, 1), "intermediate groups");
      write_attribute(h5, "ranks", {std::uint64_t(ranks)});
      std::size_t k = 0, index_number = 0;
      for (const auto &[name, item] : items)
        {
          std::vector<std::uint64_t> offsets(std::size_t(ranks) + 1, 0);
          for (int r = 0; r < ranks; ++r)
            offsets[r + 1] = offsets[r] + all[std::size_t(r) * mine.size() + k];
          const hsize_t total = offsets.back();
          const hid_t   type  = native(item->type);
          Handle        space(H5Screate_simple(1, &total, nullptr), H5Sclose, "space of " + name);
          Handle set(H5Dcreate2(h5, name.c_str(), type, space, links, H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose, "creating " + name + " in " + partial);
          write_attribute(set, "rank_offsets", offsets);
          write_attribute(set, "element_bytes", {std::uint64_t(item->element_bytes)});
          write_attribute(set, "type", {std::uint64_t(item->type)});
          write_attribute(set, "spread", {std::uint64_t(item->tag.spread)});
          write_attribute(set, "layout", {std::uint64_t(item->tag.layout)});
          write_attribute(set, "components", {components[k]});
          write_attribute(set, "ranks_differ", {std::uint64_t(lowest[k] != highest[k])});
          if (item->tag.spread == StateArchive::Spread::keyed)
            write_text_attribute(set, "index", item->tag.index);
          if (name.rfind(index_prefix, 0) == 0)
            {
              std::vector<std::uint64_t> owned(static_cast<std::size_t>(ranks));
              for (int r = 0; r < ranks; ++r)
                owned[r] = owned_all[std::size_t(r) * owned_mine.size() + index_number];
              write_attribute(set, "owned", owned);
              ++index_number;
            }
          if (total > 0)
            {
              const Handle memory = select_rows(space, offsets[rank], mine[k], 1, false, name);
              agree(H5Dwrite(set, type, memory, space, transfer, item->data.data()), comm,
                    "writing " + name + " in " + partial);
            }
          ++k;
        }
      agree(h5.release(), comm, "closing " + partial);
    }
    // Complete: it replaces the previous checkpoint.
    int renamed = 1;
    if (rank == 0)
      {
        std::error_code error;
        std::filesystem::rename(partial, file, error);
        renamed = error ? 0 : 1;
      }
    MPI_Bcast(&renamed, 1, MPI_INT, 0, comm);
    if (!renamed)
      throw std::runtime_error("cannot rename " + partial + " to " + file);
  }

  CheckpointHeader read_checkpoint_header(const std::string &file, MPI_Comm comm)
  {
    if (!std::filesystem::exists(file))
      throw std::runtime_error("there is no checkpoint " + file);
    const Handle     h5 = open_parallel(file, false, comm);
    CheckpointHeader header;
    const auto       written_on = read_attribute(h5, "ranks");
    if (written_on.size() != 1 || written_on[0] == 0)
      throw std::runtime_error(file + " does not say how many ranks wrote it");
    header.ranks = int(written_on[0]);
    const std::string name = "run/used_parameters";
    if (H5Lexists(h5, "run", H5P_DEFAULT) <= 0 || H5Lexists(h5, name.c_str(), H5P_DEFAULT) <= 0)
      throw std::runtime_error(file + " holds no " + name + " (not a checkpoint of cfm run?)");
    Handle     set(H5Dopen2(h5, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name + " in " + file);
    const auto offsets = read_attribute(set, "rank_offsets");
    if (offsets.size() < 2)
      throw std::runtime_error(file + ": item " + name + " has no offsets");
    std::vector<char> text(offsets[1] - offsets[0]);
    Handle            space(H5Dget_space(set), H5Sclose, "space of " + name);
    const Handle      memory = select_rows(space, offsets[0], text.size(), 1, false, name);
    if (!text.empty())
      check(H5Dread(set, H5T_NATIVE_UINT8, memory, space, H5P_DEFAULT, text.data()), "reading " + name + " from " + file);
    header.used_parameters.assign(text.begin(), text.end());
    return header;
  }

  StateArchive read_checkpoint(const std::string &file, MPI_Comm comm,
                               const std::map<std::string, StateArchive::Index> *indices)
  {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    if (!std::filesystem::exists(file))
      throw std::runtime_error("there is no checkpoint " + file);
    const Handle h5 = open_parallel(file, false, comm);
    const auto written_on = read_attribute(h5, "ranks");
    if (written_on.size() != 1 || written_on[0] == 0)
      throw std::runtime_error(file + " does not say how many ranks wrote it");
    const int  old_ranks = int(written_on[0]);
    const bool remapping = old_ranks != ranks;
    if (remapping && !indices)
      throw std::runtime_error(file + " was written on " + std::to_string(old_ranks) +
                               " ranks; restart it on as many (this run has " +
                               std::to_string(ranks) + "), or run the scene with 'Simulation/MPI "
                               "model = per rank', whose checkpoints restart on any rank count");
    // Every dataset, wherever it sits in the groups (the same order on every rank).
    std::vector<std::string> names;
    auto visit = [](hid_t, const char *name, const H5O_info_t *info, void *data) -> herr_t {
      if (info->type == H5O_TYPE_DATASET)
        static_cast<std::vector<std::string> *>(data)->push_back(name);
      return 0;
    };
    check(H5Ovisit2(h5, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &names, H5O_INFO_BASIC),
          "listing " + file);
    std::map<std::string, StateArchive::Item> items;
    if (remapping)
      {
        Remap remap(file, h5, comm, old_ranks, *indices);
        for (const auto &name : names)
          {
            if (name.rfind(index_prefix, 0) == 0)
              continue;
            StateArchive::Item item;
            std::string        failure;
            bool               carried = false;
            try // (what throws here throws on every rank: the attributes are the same for all)
              {
                carried = remap.item(name, item);
              }
            catch (const std::exception &e)
              {
                failure = e.what();
              }
            if (auto first = remap.take_error(); !first.empty()) // (the cause, before what it led to)
              failure = std::move(first);
            // Agreed: the lowest failing rank's message on every rank.
            if (dynamics::first_failure(failure, comm))
              throw std::runtime_error(failure);
            if (carried)
              items.emplace(name, std::move(item));
          }
        return StateArchive(std::move(items), true);
      }
    for (const auto &name : names)
      {
        if (name.rfind(index_prefix, 0) == 0)
          continue;
        Handle     set(H5Dopen2(h5, name.c_str(), H5P_DEFAULT), H5Dclose, "opening " + name + " in " + file);
        const auto offsets = read_attribute(set, "rank_offsets");
        const auto type    = StateArchive::Type(read_attribute(set, "type").at(0));
        StateArchive::Item item;
        item.type          = type;
        item.element_bytes = read_attribute(set, "element_bytes").at(0);
        if (offsets.size() != std::size_t(ranks) + 1)
          throw std::runtime_error(file + ": item " + name + " has no offsets for " + std::to_string(ranks) + " ranks");
        const hsize_t start = offsets[rank], count = offsets[rank + 1] - offsets[rank];
        item.data.resize(count * unit(type));
        Handle space(H5Dget_space(set), H5Sclose, "space of " + name);
        const Handle memory = select_rows(space, start, count, 1, false, name);
        if (offsets.back() > 0)
          check(H5Dread(set, native(type), memory, space, H5P_DEFAULT, item.data.data()),
                "reading " + name + " from " + file);
        items.emplace(name, std::move(item));
      }
    return StateArchive(std::move(items));
  }
} // namespace cfm::io
