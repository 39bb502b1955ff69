// The repository stands alone: no file in it points to documents that are
// not part of it, and every relative Markdown link of README.md and docs/
// leads to a file, and a heading, that exists.
//
// The scan covers every file under the source tree except .git, build trees
// (a directory holding CMakeCache.txt, and the top-level build/ and out/ that
// .gitignore names), SQLite files and binary files (a NUL byte). Each check
// is a function of a root directory, so the tests run it on the real tree
// and on a small tree with faults planted on purpose.
#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace mg::testing {
namespace {

namespace fs = std::filesystem;

// What no file may mention: the documents that are not part of the
// repository, and the folder they live in. Written in pieces so that this
// file does not contain them itself.
std::vector<std::string> outside_references() {
  const std::string md = ".md";
  return {std::string("SP") + "EC" + md, std::string("ARCHI") + "TECTURE" + md, std::string("STY") + "LE" + md,
          std::string("..") + "/shared"};
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

bool skipped_directory(const fs::path& root, const fs::path& dir) {
  const fs::path rel = dir.lexically_relative(root);
  return dir.filename() == ".git" || rel == "build" || rel == "out" || fs::exists(dir / "CMakeCache.txt");
}

bool skipped_file(const fs::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".db" || ext == ".db-wal" || ext == ".db-shm";
}

// Every file of the tree that is scanned, relative to `root`, sorted.
std::vector<fs::path> tree_files(const fs::path& root) {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory()) {
      if (skipped_directory(root, it->path())) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && !skipped_file(it->path())) files.push_back(it->path().lexically_relative(root));
  }
  std::sort(files.begin(), files.end());
  return files;
}

// "FILE:LINE: mentions NAME" for every line of a text file that mentions one
// of outside_references().
std::vector<std::string> outside_mentions(const fs::path& root) {
  std::vector<std::string> problems;
  const std::vector<std::string> names = outside_references();
  for (const fs::path& rel : tree_files(root)) {
    const std::string text = read_file(root / rel);
    if (text.find('\0') != std::string::npos) continue;  // binary
    std::istringstream lines(text);
    std::string line;
    for (int n = 1; std::getline(lines, line); ++n) {
      for (const std::string& name : names) {
        if (line.find(name) != std::string::npos) {
          problems.push_back(rel.string() + ":" + std::to_string(n) + ": mentions " + name);
        }
      }
    }
  }
  return problems;
}

// The anchor GitHub gives a heading: lower case, spaces become '-', other
// punctuation (backticks, dots, colons, parentheses ...) is dropped.
std::string heading_anchor(const std::string& heading) {
  std::string anchor;
  for (const char ch : heading) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '_') {
      anchor += static_cast<char>(std::tolower(c));
    } else if (c == ' ') {
      anchor += '-';
    } else if (c >= 0x80) {
      anchor += ch;  // part of a non-ASCII letter
    }
  }
  return anchor;
}

// A line without its inline code spans (`...`), which hold no links.
std::string without_code_spans(const std::string& line) {
  std::string out;
  for (std::size_t i = 0; i < line.size();) {
    if (line[i] != '`') {
      out += line[i++];
      continue;
    }
    std::size_t end = line.find_first_not_of('`', i);
    if (end == std::string::npos) end = line.size();
    const std::size_t run = end - i;
    const std::size_t close = line.find(std::string(run, '`'), i + run);
    if (close == std::string::npos) {
      out += line.substr(i, run);
      i += run;
    } else {
      i = close + run;
    }
  }
  return out;
}

struct MarkdownLink {
  int line = 0;
  std::string target;
};

struct MarkdownPage {
  std::vector<MarkdownLink> links;
  std::set<std::string> anchors;
};

// The links ([text](target), ![alt](target), [label]: target) and heading
// anchors of a Markdown text, outside fenced code blocks.
MarkdownPage parse_markdown(const std::string& text) {
  static const std::regex inline_link(R"(\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\))");
  static const std::regex reference(R"(^\s*\[[^\]]+\]:\s*<?([^\s>]+)>?)");
  static const std::regex heading(R"(^#{1,6}\s+(.*?)\s*#*\s*$)");
  MarkdownPage page;
  std::map<std::string, int> seen;
  std::istringstream lines(text);
  std::string raw;
  bool fenced = false;
  for (int n = 1; std::getline(lines, raw); ++n) {
    const std::size_t start = raw.find_first_not_of(' ');
    if (start != std::string::npos && (raw.compare(start, 3, "```") == 0 || raw.compare(start, 3, "~~~") == 0)) {
      fenced = !fenced;
      continue;
    }
    if (fenced) continue;
    std::smatch m;
    if (std::regex_match(raw, m, heading)) {
      const std::string anchor = heading_anchor(m[1].str());
      const int count = seen[anchor]++;
      page.anchors.insert(count == 0 ? anchor : anchor + "-" + std::to_string(count));
    }
    const std::string line = without_code_spans(raw);
    if (std::regex_search(line, m, reference)) page.links.push_back({n, m[1].str()});
    for (auto it = std::sregex_iterator(line.begin(), line.end(), inline_link); it != std::sregex_iterator(); ++it) {
      page.links.push_back({n, (*it)[1].str()});
    }
  }
  return page;
}

// Empty when `target`, a link of the page `page` (relative to `root`),
// leads to an existing file and heading; else what is wrong with it.
std::string link_problem(const fs::path& root, const fs::path& page, const MarkdownPage& parsed,
                         const std::string& target) {
  static const std::regex scheme(R"(^[A-Za-z][A-Za-z0-9+.-]*:)");
  if (std::regex_search(target, scheme)) return "";  // http:, https:, mailto: ...
  const std::size_t hash = target.find('#');
  const std::string file = target.substr(0, hash);
  const std::string fragment = hash == std::string::npos ? "" : target.substr(hash + 1);
  fs::path resolved = page;
  if (!file.empty()) {
    resolved = (page.parent_path() / file).lexically_normal();
    const std::string first = resolved.empty() ? ".." : resolved.begin()->string();
    if (first == ".." || resolved.is_absolute()) return "points outside the repository";
    if (!fs::exists(root / resolved)) return "no such file";
  }
  if (fragment.empty()) return "";
  if (resolved.extension() != ".md") return "";
  const MarkdownPage other = file.empty() ? parsed : parse_markdown(read_file(root / resolved));
  if (other.anchors.count(fragment) == 0) return "no heading #" + fragment + " in " + resolved.string();
  return "";
}

struct LinkReport {
  std::vector<std::string> problems;  // "PAGE:LINE: link TARGET: WHAT"
  int pages = 0;
  int links = 0;
};

// Checks the relative links of README.md and of every docs/*.md.
LinkReport check_markdown_links(const fs::path& root) {
  LinkReport report;
  std::vector<fs::path> pages;
  for (const fs::path& rel : tree_files(root)) {
    const bool readme = rel == "README.md";
    const bool doc = rel.parent_path() == "docs" && rel.extension() == ".md";
    if (readme || doc) pages.push_back(rel);
  }
  for (const fs::path& page : pages) {
    const MarkdownPage parsed = parse_markdown(read_file(root / page));
    ++report.pages;
    for (const MarkdownLink& link : parsed.links) {
      ++report.links;
      const std::string problem = link_problem(root, page, parsed, link.target);
      if (!problem.empty()) {
        report.problems.push_back(page.string() + ":" + std::to_string(link.line) + ": link " + link.target + ": " +
                                  problem);
      }
    }
  }
  return report;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += line + "\n";
  return out;
}

class TempTree {
 public:
  TempTree() {
    std::string pattern = (fs::temp_directory_path() / "mg-repository-test-XXXXXX").string();
    const char* made = mkdtemp(pattern.data());
    if (made != nullptr) root_ = made;
  }
  ~TempTree() {
    std::error_code ec;
    if (!root_.empty()) fs::remove_all(root_, ec);
  }
  TempTree(const TempTree&) = delete;
  TempTree& operator=(const TempTree&) = delete;

  const fs::path& root() const { return root_; }
  void write(const std::string& rel, const std::string& text) const {
    fs::create_directories((root_ / rel).parent_path());
    std::ofstream(root_ / rel, std::ios::binary) << text;
  }

 private:
  fs::path root_;
};

const fs::path kRoot = MG_SOURCE_DIR;

TEST(Repository, NoFileMentionsDocumentsOutsideTheRepository) {
  const std::vector<fs::path> files = tree_files(kRoot);
  // The scan reaches the tree's text: the README, the docs, the build files
  // and this test itself.
  for (const char* expected : {"README.md", "docs/model.md", "CMakeLists.txt",
                               "tests/unit/repository/self_contained_test.cc"}) {
    EXPECT_TRUE(std::find(files.begin(), files.end(), fs::path(expected)) != files.end()) << expected;
  }
  const std::vector<std::string> problems = outside_mentions(kRoot);
  EXPECT_TRUE(problems.empty()) << joined(problems);
}

TEST(Repository, MarkdownLinksLeadToExistingFilesAndHeadings) {
  const LinkReport report = check_markdown_links(kRoot);
  EXPECT_GE(report.pages, 10);
  EXPECT_GE(report.links, 50);
  EXPECT_TRUE(report.problems.empty()) << joined(report.problems);
}

TEST(Repository, HeadingAnchorsFollowGitHub) {
  EXPECT_EQ(heading_anchor("The vision study"), "the-vision-study");
  EXPECT_EQ(heading_anchor("`status --json`"), "status---json");
  EXPECT_EQ(heading_anchor("1. Units and frames"), "1-units-and-frames");
  EXPECT_EQ(heading_anchor("Commit pipeline (`coordinator/experiment/step_writer.h`)"),
            "commit-pipeline-coordinatorexperimentstep_writerh");
}

TEST(Repository, PlantedFaultsAreFound) {
  TempTree tree;
  ASSERT_FALSE(tree.root().empty());
  const std::vector<std::string> names = outside_references();
  tree.write("README.md",
             "# Top\n"
             "[ok](docs/a.md), [heading](docs/a.md#second-part), [web](https://example.org/x.md)\n"
             "[missing](docs/missing.md) and [out](../elsewhere.md)\n"
             "[bad anchor](docs/a.md#no-such-part) [here](#top) [not here](#bottom)\n"
             "`[code](not-a-link.md)`\n"
             "```\n[fenced](not-a-link-either.md)\n```\n"
             "[label]: docs/gone.md\n");
  tree.write("docs/a.md", "# A\n\n## Second part\n\nSee " + names[0] + ".\n");
  tree.write("src/x.h", "// see " + names[1] + "\n// and " + names[3] + "/y\n");
  tree.write("build/ci/CMakeCache.txt", names[2] + "\n");
  tree.write("other/build-tree/CMakeCache.txt", names[2] + "\n");
  tree.write("data/blob.bin", std::string("\0", 1) + names[2]);

  const std::vector<std::string> expected_mentions = {
      "docs/a.md:5: mentions " + names[0],
      "src/x.h:1: mentions " + names[1],
      "src/x.h:2: mentions " + names[3],
  };
  EXPECT_EQ(outside_mentions(tree.root()), expected_mentions);

  const LinkReport report = check_markdown_links(tree.root());
  const std::vector<std::string> expected_links = {
      "README.md:3: link docs/missing.md: no such file",
      "README.md:3: link ../elsewhere.md: points outside the repository",
      "README.md:4: link docs/a.md#no-such-part: no heading #no-such-part in docs/a.md",
      "README.md:4: link #bottom: no heading #bottom in README.md",
      "README.md:9: link docs/gone.md: no such file",
  };
  EXPECT_EQ(report.problems, expected_links);
  EXPECT_EQ(report.pages, 2);
}

}  // namespace
}  // namespace mg::testing
