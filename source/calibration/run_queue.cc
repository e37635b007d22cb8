// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The calibration's laboratory runs as separate processes of this executable,
// a few at a time, each in its own directory: a run is the same `cfm run` a user
// types (its used.prm, summary.json, curves and pictures are there to look at),
// a crash of one cannot take the others with it, and a finished run is never
// redone when the calibration is started again.
#include <cfm/calibration/calibrate.h>
#include <cfm/io/scene.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char **environ;

namespace cfm::calibration
{
  double LabResult::number(const std::string &key) const
  {
    const auto it = values.find(key);
    return it == values.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
  }

  namespace
  {
    volatile std::sig_atomic_t stop_signal = 0;
    extern "C" void on_stop(const int s) { stop_signal = s; }

    void flatten(const boost::property_tree::ptree &tree, const std::string &prefix,
                 std::map<std::string, double> &out, std::string &status)
    {
      for (const auto &[key, child] : tree)
        {
          const std::string name = prefix.empty() ? key : prefix + "." + key;
          if (!child.empty())
            {
              flatten(child, name, out, status);
              continue;
            }
          const auto &text = child.data();
          if (name == "status")
            status = text;
          if (text == "true" || text == "false")
            {
              out[name] = text == "true";
              continue;
            }
          char        *end   = nullptr;
          const double value = std::strtod(text.c_str(), &end);
          if (!text.empty() && end && *end == '\0')
            out[name] = value;
        }
    }

    std::string read_text(const std::filesystem::path &file);

    /// The scene's mesh or geometry file as the run reads it (`Mesh/File` after
    /// the settings over the scene), relative to the scene. Empty if none.
    std::filesystem::path mesh_file(const LabRun &run, const std::string &scene_text)
    {
      std::vector<io::Setting> settings;
      for (const auto &x : run.settings)
        settings.push_back(io::parse_setting(x));
      const std::string file = io::entry_value(io::apply_settings(scene_text, settings), {"Mesh"}, "File");
      if (file.empty())
        return {};
      const std::filesystem::path path(file);
      return path.is_absolute() ? path : std::filesystem::path(run.scene).parent_path() / path;
    }

    /// What makes a run: its scene (path and text: an edited scene is run again),
    /// the text of its mesh or geometry file (an edited mesh too) and the settings
    /// over it.
    std::string settings_text(const LabRun &run)
    {
      const auto  text = read_text(run.scene);
      char        hash[32];
      std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string>{}(text));
      std::string s = "scene = " + run.scene + "\nscene text hash = " + hash + "\n";
      const auto  mesh = mesh_file(run, text);
      if (!mesh.empty() && std::filesystem::exists(mesh))
        {
          std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string>{}(read_text(mesh)));
          s += "mesh text hash = " + std::string(hash) + "\n";
        }
      for (const auto &x : run.settings)
        s += x + "\n";
      // The solver itself: a rebuilt executable reruns every run (kept runs of an
      // older build would stand in for the new code's answers, e.g. in a local
      // ctest's reproduce_* checks).
      std::error_code error;
      const auto      self = std::filesystem::read_symlink("/proc/self/exe", error);
      if (!error)
        {
          const auto size = std::filesystem::file_size(self, error);
          const auto time = std::filesystem::last_write_time(self, error).time_since_epoch().count();
          s += "solver = " + self.string() + " " + std::to_string(size) + " bytes, written " +
               std::to_string(time) + "\n";
        }
      return s;
    }

    std::string read_text(const std::filesystem::path &file)
    {
      std::ifstream in(file);
      std::stringstream s;
      s << in.rdbuf();
      return s.str();
    }

    /// A finished run's result, read from its directory.
    LabResult read_result(const std::filesystem::path &dir)
    {
      LabResult r;
      r.log = (dir / "log.txt").string();
      const auto summary = dir / "summary.json";
      if (!std::filesystem::exists(summary))
        {
          r.status = "no summary.json";
          return r;
        }
      try
        {
          boost::property_tree::ptree tree;
          boost::property_tree::read_json(summary.string(), tree);
          flatten(tree, "", r.values, r.status);
        }
      catch (const std::exception &e)
        {
          r.status = std::string("unreadable summary.json: ") + e.what();
          return r;
        }
      r.completed = r.status == "completed";
      r.seconds   = r.number("wall_time_s");
      return r;
    }

    std::string clock(const double seconds)
    {
      const long s = std::lround(std::max(0.0, seconds));
      char       b[32];
      if (s >= 3600)
        std::snprintf(b, sizeof b, "%ldh%02ldm", s / 3600, (s / 60) % 60);
      else
        std::snprintf(b, sizeof b, "%ldm%02lds", s / 60, s % 60);
      return b;
    }
  } // namespace

  std::vector<LabResult> run_all(const std::vector<LabRun> &runs, const std::string &runs_dir,
                                 unsigned jobs, const std::string &stage)
  {
    namespace fs = std::filesystem;
    if (jobs == 0)
      jobs = std::max(1u, std::thread::hardware_concurrency());
    std::vector<LabResult> results(runs.size());
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < runs.size(); ++i)
      {
        const fs::path dir = fs::path(runs_dir) / runs[i].id;
        if (fs::exists(dir / "settings.txt") && read_text(dir / "settings.txt") == settings_text(runs[i]))
          {
            results[i] = read_result(dir);
            if (results[i].completed)
              continue;
          }
        todo.push_back(i);
      }
    const std::size_t reused = runs.size() - todo.size();
    std::cout << "calibrate: " << stage << ": " << runs.size() << " runs";
    if (reused > 0)
      std::cout << " (" << reused << " done before, kept)";
    std::cout << ", " << std::min<std::size_t>(jobs, todo.size()) << " at a time\n" << std::flush;
    if (todo.empty())
      return results;

    struct sigaction action = {}, old_int = {}, old_term = {};
    action.sa_handler       = on_stop; // no SA_RESTART: waitpid returns on a signal
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int);
    sigaction(SIGTERM, &action, &old_term);
    stop_signal = 0;

    const std::string self = fs::read_symlink("/proc/self/exe").string();
    std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
    const auto  start = std::chrono::steady_clock::now();
    std::size_t next = 0, finished = 0;
    double      busy_seconds = 0; // sum of the finished runs' wall times

    auto launch = [&](const std::size_t i) {
      const fs::path dir = fs::path(runs_dir) / runs[i].id;
      fs::create_directories(dir);
      fs::remove(dir / "summary.json");
      std::ofstream(dir / "settings.txt") << settings_text(runs[i]);
      std::vector<std::string> args{self, "run", runs[i].scene, "--output", dir.string(), "--quiet"};
      for (const auto &s : runs[i].settings)
        args.insert(args.end(), {"--set", s});
      std::vector<char *> argv;
      for (auto &a : args)
        argv.push_back(a.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t files;
      posix_spawn_file_actions_init(&files);
      const std::string log = (dir / "log.txt").string();
      posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&files, 1, 2);
      posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
      pid_t     pid  = 0;
      const int code = posix_spawn(&pid, self.c_str(), &files, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&files);
      if (code != 0)
        throw std::runtime_error("cannot start '" + self + "': " + std::strerror(code));
      running[pid] = {i, std::chrono::steady_clock::now()};
    };

    while (finished < todo.size())
      {
        while (stop_signal == 0 && running.size() < jobs && next < todo.size())
          launch(todo[next++]);
        if (running.empty())
          break; // stopped with nothing running
        int         wstatus = 0;
        const pid_t pid     = waitpid(-1, &wstatus, 0);
        if (pid < 0)
          {
            if (errno == EINTR)
              {
                // Passed on as SIGTERM: a run stops cleanly on it even when the
                // terminal's Ctrl-C reached it too (a second SIGINT would end it
                // at once, without its summary).
                for (const auto &r : running)
                  kill(r.first, SIGTERM);
                continue;
              }
            throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
          }
        const auto it = running.find(pid);
        if (it == running.end())
          continue;
        const auto [i, began] = it->second;
        running.erase(it);
        ++finished;
        const fs::path dir = fs::path(runs_dir) / runs[i].id;
        results[i]         = read_result(dir);
        const double took  = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
        busy_seconds += took;
        if (!results[i].completed && results[i].status == "no summary.json")
          results[i].status = WIFEXITED(wstatus) ? "exit code " + std::to_string(WEXITSTATUS(wstatus)) +
                                                     ", no summary.json" :
                                                   "killed by signal " + std::to_string(WTERMSIG(wstatus));
        // ETA: the remaining runs at the mean run time so far, `jobs` at a time.
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double left    = double(todo.size() - finished);
        const double eta     = busy_seconds / double(finished) * left / double(std::min<std::size_t>(jobs, todo.size()));
        std::cout << "calibrate: " << stage << " " << finished << "/" << todo.size() << "  " << runs[i].id
                  << " " << (results[i].completed ? "done" : results[i].status) << " in " << clock(took)
                  << "  elapsed " << clock(elapsed);
        if (finished < todo.size() && stop_signal == 0)
          std::cout << "  ETA " << clock(eta);
        std::cout << '\n' << std::flush;
        if (stop_signal != 0 && running.empty())
          break;
      }
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    if (stop_signal != 0)
      throw Interrupted();
    return results;
  }
} // namespace cfm::calibration
