// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A checkpoint written on the ranks of MPI_COMM_WORLD and read on fewer (issue 11,
// item 5: restart on another rank count; io::read_checkpoint's remap). 50
// entities with sparse keys are spread over the writers, each writer listing its
// owned entities first and then two ghosts whose rows are wrong on purpose (a
// reader must take the owner's row). Read on 2 ranks and on 1, under another
// ownership with other ghosts, every rank must get exactly the owner's values of
// every entity it lists (interleaved and by-component layouts, bytes and
// doubles), the sums' totals on rank 0 and zeros elsewhere, rank 0's value of the
// "same" and "root" items, nothing of the "own" ones (loading one says why), and
// the "rebuilt" ones left as they were. A key the file does not hold, and an item
// marked equal that was not, are refused on every rank with a message.
//
//   mpirun -np 3 verify_checkpoint_remap DIR
#include "mpi_checks.h"

#include <cfm/io/checkpoint_file.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

using cfm::io::StateArchive;
using cfm::test::check;

namespace
{
  constexpr std::size_t n_entities = 50;
  std::uint64_t         key_of(const std::size_t e) { return 1000 + 7 * std::uint64_t(e); }
  double                u_of(const std::size_t e, const int c) { return c == 0 ? e + 0.25 : -double(e); }
  double                h_of(const std::size_t e, const int c) { return 100.0 * c + double(e); }

  /// The entities a rank lists: those with e * stride % ranks == rank, then
  /// `ghosts` of the others (the next entities after its first ones).
  std::vector<std::size_t> listed(const int rank, const int ranks, const std::size_t stride,
                                  std::size_t &owned, const std::size_t ghosts)
  {
    std::vector<std::size_t> mine, others;
    for (std::size_t e = 0; e < n_entities; ++e)
      (int(e * stride % std::size_t(ranks)) == rank ? mine : others).push_back(e);
    owned = mine.size();
    for (std::size_t g = 0; g < ghosts && g < others.size(); ++g)
      mine.push_back(others[(7 * g + std::size_t(rank)) % others.size()]);
    return mine;
  }

  /// The message of what f throws (empty: nothing).
  template <typename F>
  std::string error_of(F &&f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return {};
  }

  StateArchive::Index index_of(const std::vector<std::size_t> &entities, const std::size_t owned)
  {
    StateArchive::Index index;
    for (const auto e : entities)
      index.keys.push_back(key_of(e));
    index.owned = owned;
    return index;
  }

  /// The writers' items (wrong ghost rows: 1e6 + ...).
  void write_items(StateArchive &a, const int rank, const std::vector<std::size_t> &entities,
                   const std::size_t owned)
  {
    const std::size_t n = entities.size();
    std::vector<double> u(2 * n), h(3 * n);
    std::vector<unsigned char> flag(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        const bool ghost = i >= owned;
        for (int c = 0; c < 2; ++c)
          u[2 * i + c] = ghost ? 1e6 + i : u_of(entities[i], c);
        for (int c = 0; c < 3; ++c)
          h[c * n + i] = ghost ? -1e6 : h_of(entities[i], c);
        flag[i] = ghost ? 0 : (unsigned char)(1 + entities[i] % 200);
      }
    std::vector<double> empty, pair = {double(rank + 1), 0.5};
    std::string         parameters = "set Title = remap test\n"; // (read_checkpoint_header's)
    a.text("run/used_parameters", parameters);
    a.index("thing", index_of(entities, owned));
    a.enter("f");
    a.vector("u", u, StateArchive::per("thing"));
    a.vector("h", h, StateArchive::per("thing", StateArchive::Layout::by_component));
    a.vector("flag", flag, StateArchive::per("thing"));
    a.vector("empty", empty, StateArchive::per("thing"));
    double work = rank + 1, root = 10.0 * rank;
    a.value("work", work, StateArchive::sum());
    a.vector("pair", pair, StateArchive::sum());
    std::uint64_t step = 42;
    a.value("step", step);
    std::string text = "the same text";
    a.text("text", text);
    a.value("root", root, StateArchive::root());
    std::vector<unsigned> mine = {unsigned(rank)}, derived = {7u, unsigned(rank)};
    a.vector("mine", mine);
    a.vector("derived", derived, StateArchive::rebuilt());
    a.leave();
  }
} // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const std::string dir  = argc > 1 ? argv[1] : ".";
  const std::string file = dir + "/remap_test.h5", bad_file = dir + "/remap_test_bad.h5";

  // Written on every rank of the world.
  {
    std::size_t  owned    = 0;
    const auto   entities = listed(rank, ranks, 1, owned, 2);
    StateArchive a(StateArchive::Mode::save);
    write_items(a, rank, entities, owned);
    cfm::io::write_checkpoint(file, a, MPI_COMM_WORLD);
    // An item marked equal on every rank that is not.
    StateArchive bad(StateArchive::Mode::save);
    write_items(bad, rank, entities, owned);
    double differs = rank;
    bad.value("f/differs", differs);
    cfm::io::write_checkpoint(bad_file, bad, MPI_COMM_WORLD);
  }
  const auto header = cfm::io::read_checkpoint_header(file, MPI_COMM_WORLD);
  check(header.ranks == ranks && header.used_parameters == "set Title = remap test\n",
        "the header: " + std::to_string(header.ranks) + " ranks, '" + header.used_parameters + "'");

  // Read on as many (each its own bytes) and on fewer ranks (remapped).
  for (const int readers : {ranks, 2, 1})
    {
      if (readers > ranks)
        continue;
      MPI_Comm comm;
      MPI_Comm_split(MPI_COMM_WORLD, rank < readers ? 0 : MPI_UNDEFINED, rank, &comm);
      if (comm == MPI_COMM_NULL)
        continue;
      const std::string on = " (read on " + std::to_string(readers) + " of " + std::to_string(ranks) + ")";
      std::size_t       owned = 0;
      // Another ownership (stride 3) and other ghosts on another count.
      const auto entities = readers == ranks ? listed(rank, ranks, 1, owned, 2) : listed(rank, readers, 3, owned, 4);
      std::map<std::string, StateArchive::Index> indices{{"thing", index_of(entities, owned)}};
      StateArchive a = cfm::io::read_checkpoint(file, comm, readers == ranks ? nullptr : &indices);
      check(a.remapped() == (readers != ranks), "remapped()" + on);
      std::vector<double>        u, h, empty, pair;
      std::vector<unsigned char> flag;
      std::vector<unsigned>      derived = {99u};
      double                     work = -1, root = -1;
      std::uint64_t              step = 0;
      std::string                text;
      a.enter("f");
      a.vector("u", u, StateArchive::per("thing"));
      a.vector("h", h, StateArchive::per("thing", StateArchive::Layout::by_component));
      a.vector("flag", flag, StateArchive::per("thing"));
      a.vector("empty", empty, StateArchive::per("thing"));
      a.value("work", work, StateArchive::sum());
      a.vector("pair", pair, StateArchive::sum());
      a.value("step", step);
      a.text("text", text);
      a.value("root", root, StateArchive::root());
      a.vector("derived", derived, StateArchive::rebuilt());
      const std::size_t n = entities.size();
      check(u.size() == 2 * n && h.size() == 3 * n && flag.size() == n && empty.empty(),
            "sizes " + std::to_string(u.size()) + ", " + std::to_string(h.size()) + ", " +
              std::to_string(flag.size()) + " for " + std::to_string(n) + " entities" + on);
      if (u.size() == 2 * n && h.size() == 3 * n && flag.size() == n)
        for (std::size_t i = 0; i < n; ++i)
          {
            // On as many ranks: the bytes as written (a ghost's wrong row too).
            const bool as_written_ghost = readers == ranks && i >= owned;
            const std::size_t e = entities[i];
            for (int c = 0; c < 2; ++c)
              check(u[2 * i + c] == (as_written_ghost ? 1e6 + i : u_of(e, c)),
                    "u of entity " + std::to_string(e) + on);
            for (int c = 0; c < 3; ++c)
              check(h[c * n + i] == (as_written_ghost ? -1e6 : h_of(e, c)), "h of entity " + std::to_string(e) + on);
            check(flag[i] == (as_written_ghost ? 0 : 1 + e % 200), "flag of entity " + std::to_string(e) + on);
          }
      int reader = 0;
      MPI_Comm_rank(comm, &reader);
      const bool   remapped = readers != ranks;
      // A sum: each writer's share; remapped, the total on rank 0 and 0 elsewhere.
      const double total = remapped ? (reader == 0 ? ranks * (ranks + 1) / 2.0 : 0.0) : rank + 1.0;
      check(work == total, "sum: " + std::to_string(work) + " against " + std::to_string(total) + on);
      check(pair.size() == 2 && pair[0] == total &&
              pair[1] == (remapped ? (reader == 0 ? 0.5 * ranks : 0.0) : 0.5),
            "vector sum" + on);
      check(step == 42 && text == "the same text", "same items" + on);
      check(root == (remapped ? 0.0 : 10.0 * rank), "root item: " + std::to_string(root) + on);
      check(derived == (remapped ? std::vector<unsigned>{99u} : std::vector<unsigned>{7u, unsigned(rank)}),
            "rebuilt item" + on);
      if (remapped)
        {
          std::vector<unsigned> mine;
          check(error_of([&] { a.vector("mine", mine); }).find("restart on as many ranks") != std::string::npos, "an own item is not carried to another rank count" + on);
          // A key the file does not hold: refused on every rank.
          auto wrong = indices;
          if (reader == 0)
            wrong["thing"].keys.back() = 5;
          std::string message = error_of([&] { cfm::io::read_checkpoint(file, comm, &wrong); });
          check(message.find("does not hold this model's things: 1 of them have no state there") != std::string::npos,
                "an unknown key is refused on every rank: '" + message + "'" + on);
          message = error_of([&] { cfm::io::read_checkpoint(bad_file, comm, &indices); });
          check(message.find("f/differs differed between the ranks") != std::string::npos,
                "an item marked equal that was not is refused: '" + message + "'" + on);
        }
      a.leave();
      MPI_Comm_free(&comm);
    }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0)
    std::filesystem::remove(file), std::filesystem::remove(bad_file);
  return cfm::test::finish_checks();
}
