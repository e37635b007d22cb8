// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Checkpoints in parallel HDF5 (issue 11, item 5): every rank's StateArchive in
// one file, an item per dataset (its element type native, the ranks' values end
// to end), the ranks' offsets and the element size as attributes. The same rank
// count reads back exactly its own values: a restart is bitwise.
#include "hdf5_support.h"

#include <cfm/io/checkpoint_file.h>

#include <cstdint>
#include <filesystem>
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
    std::vector<std::uint64_t> read_attribute(hid_t object, const char *name)
    {
      Handle  attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, std::string("attribute ") + name);
      Handle  space(H5Aget_space(attribute), H5Sclose, "attribute space");
      const auto n = H5Sget_simple_extent_npoints(space);
      std::vector<std::uint64_t> values(std::size_t(std::max<hssize_t>(n, 0)));
      check(H5Aread(attribute, H5T_NATIVE_UINT64, values.data()), std::string("attribute ") + name);
      return values;
    }
  } // namespace

  void write_checkpoint(const std::string &file, const StateArchive &archive, MPI_Comm comm)
  {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    const auto &items = archive.items();
    // Every rank must hold the same items (names, types): their count and a
    // checksum of the names and types, agreed.
    {
      std::uint64_t digest[2] = {items.size(), 1469598103934665603ull};
      for (const auto &[name, item] : items)
        for (const char c : name + char(item.type) + char(item.element_bytes))
          digest[1] = (digest[1] ^ std::uint64_t(static_cast<unsigned char>(c))) * 1099511628211ull;
      std::uint64_t lowest[2], highest[2];
      MPI_Allreduce(digest, lowest, 2, MPI_UINT64_T, MPI_MIN, comm);
      MPI_Allreduce(digest, highest, 2, MPI_UINT64_T, MPI_MAX, comm);
      if (lowest[0] != highest[0] || lowest[1] != highest[1])
        throw std::runtime_error("writing " + file + ": the ranks hold different state items");
    }
    // Each item's length on every rank, in values of its type.
    std::vector<std::uint64_t> mine;
    double                     bytes = 0;
    for (const auto &[name, item] : items)
      {
        mine.push_back(item.data.size() / unit(item.type));
        bytes += double(item.data.size());
      }
    std::vector<std::uint64_t> all(mine.size() * std::size_t(ranks));
    MPI_Allgather(mine.data(), int(mine.size()), MPI_UINT64_T, all.data(), int(mine.size()),
                  MPI_UINT64_T, comm);
    const std::string partial = file + ".part";
    ensure_room(partial, bytes, comm);

    {
      Handle       h5       = open_parallel(partial, true, comm);
      const Handle transfer = collective_transfer();
      Handle links(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "link list");
      check(H5Pset_create_intermediate_group(links, 1), "intermediate groups");
      write_attribute(h5, "ranks", {std::uint64_t(ranks)});
      std::size_t k = 0;
      for (const auto &[name, item] : items)
        {
          std::vector<std::uint64_t> offsets(std::size_t(ranks) + 1, 0);
          for (int r = 0; r < ranks; ++r)
            offsets[r + 1] = offsets[r] + all[std::size_t(r) * mine.size() + k];
          const hsize_t total = offsets.back();
          const hid_t   type  = native(item.type);
          Handle        space(H5Screate_simple(1, &total, nullptr), H5Sclose, "space of " + name);
          Handle set(H5Dcreate2(h5, name.c_str(), type, space, links, H5P_DEFAULT, H5P_DEFAULT),
                     H5Dclose, "creating " + name + " in " + partial);
          write_attribute(set, "rank_offsets", offsets);
          write_attribute(set, "element_bytes", {std::uint64_t(item.element_bytes)});
          write_attribute(set, "type", {std::uint64_t(item.type)});
          if (total > 0)
            {
              const Handle memory = select_rows(space, offsets[rank], mine[k], 1, false, name);
              agree(H5Dwrite(set, type, memory, space, transfer, item.data.data()), comm,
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

  StateArchive read_checkpoint(const std::string &file, MPI_Comm comm)
  {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    if (!std::filesystem::exists(file))
      throw std::runtime_error("there is no checkpoint " + file);
    const Handle h5 = open_parallel(file, false, comm);
    const auto written_on = read_attribute(h5, "ranks");
    if (written_on.size() != 1 || written_on[0] != std::uint64_t(ranks))
      throw std::runtime_error(file + " was written on " +
                               std::to_string(written_on.empty() ? 0 : written_on[0]) +
                               " ranks; restart it on as many (this run has " +
                               std::to_string(ranks) + ")");
    // Every dataset, wherever it sits in the groups.
    std::vector<std::string> names;
    auto visit = [](hid_t, const char *name, const H5O_info_t *info, void *data) -> herr_t {
      if (info->type == H5O_TYPE_DATASET)
        static_cast<std::vector<std::string> *>(data)->push_back(name);
      return 0;
    };
    check(H5Ovisit2(h5, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &names, H5O_INFO_BASIC),
          "listing " + file);
    std::map<std::string, StateArchive::Item> items;
    for (const auto &name : names)
      {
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
