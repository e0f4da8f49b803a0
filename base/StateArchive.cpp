#include "base/StateArchive.hpp"

#include <cstring>

#include "base/Error.hpp"

namespace flexdie {
namespace {
constexpr char kMagic[4] = {'F', 'L', 'X', 'S'};
constexpr std::int64_t kFormatVersion = 3;
}  // namespace

StateWriter::StateWriter(const std::string& kind) {
  raw(kMagic, sizeof kMagic);
  putInt(kFormatVersion);
  put(kind);
}

void StateWriter::raw(const void* data, std::size_t size) {
  bytes_.append(static_cast<const char*>(data), size);
}

void StateWriter::put(const std::string& text) {
  putInt(static_cast<std::int64_t>(text.size()));
  raw(text.data(), text.size());
}

void StateWriter::put(const std::vector<double>& values) {
  putInt(static_cast<std::int64_t>(values.size()));
  for (double v : values) put(v);
}

void StateWriter::put(const std::map<std::string, double>& values) {
  putInt(static_cast<std::int64_t>(values.size()));
  for (const auto& [name, value] : values) {
    put(name);
    put(value);
  }
}

void StateWriter::put(const Eigen::SparseMatrix<double>& m) {
  putInt(m.rows());
  putInt(m.cols());
  putInt(m.nonZeros());
  for (int j = 0; j < m.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, j); it; ++it) {
      putInt(it.row());
      putInt(it.col());
      put(it.value());
    }
}

StateReader::StateReader(std::string bytes, const std::string& kind, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)) {
  char magic[4];
  raw(magic, sizeof magic);
  check(std::memcmp(magic, kMagic, sizeof magic) == 0, "not a flexdie state file");
  const std::int64_t version = getInt();
  check(version == kFormatVersion, "state format version " + std::to_string(version) +
                                       ", this build reads version " +
                                       std::to_string(kFormatVersion));
  const std::string found = getString();
  check(found == kind, "the state of '" + found + "', expected '" + kind + "'");
}

void StateReader::check(bool condition, const std::string& what) const {
  if (!condition) throw UserError(source_ + ": " + what);
}

void StateReader::raw(void* data, std::size_t size) {
  check(position_ + size <= bytes_.size(),
        "truncated (ends at byte " + std::to_string(bytes_.size()) + ")");
  std::memcpy(data, bytes_.data() + position_, size);
  position_ += size;
}

double StateReader::get() {
  double v;
  raw(&v, sizeof v);
  return v;
}

std::int64_t StateReader::getInt() {
  std::int64_t v;
  raw(&v, sizeof v);
  return v;
}

std::string StateReader::getString() {
  const std::int64_t n = getInt();
  check(n >= 0 && position_ + std::size_t(n) <= bytes_.size(), "truncated string");
  std::string s = bytes_.substr(position_, std::size_t(n));
  position_ += std::size_t(n);
  return s;
}

std::vector<double> StateReader::getDoubles() {
  const std::int64_t n = getInt();
  check(n >= 0 && position_ + 8 * std::size_t(n) <= bytes_.size(), "truncated list");
  std::vector<double> values(static_cast<std::size_t>(n));
  for (double& v : values) v = get();
  return values;
}

std::map<std::string, double> StateReader::getMap() {
  const std::int64_t n = getInt();
  check(n >= 0, "a negative count");
  std::map<std::string, double> values;
  for (std::int64_t k = 0; k < n; ++k) {
    std::string name = getString();
    values[name] = get();
  }
  return values;
}

Eigen::MatrixXd StateReader::getMatrix() {
  const std::int64_t rows = getInt(), cols = getInt();
  check(rows >= 0 && cols >= 0 && position_ + 8 * std::size_t(rows * cols) <= bytes_.size(),
        "truncated matrix");
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = get();
  return m;
}

Eigen::VectorXd StateReader::getVector() {
  const Eigen::MatrixXd m = getMatrix();
  check(m.cols() == 1 || m.size() == 0, "a matrix where a vector was expected");
  return m.size() == 0 ? Eigen::VectorXd() : Eigen::VectorXd(m.col(0));
}

Eigen::SparseMatrix<double> StateReader::getSparse() {
  const std::int64_t rows = getInt(), cols = getInt(), n = getInt();
  check(rows >= 0 && cols >= 0 && n >= 0 && position_ + 24 * std::size_t(n) <= bytes_.size(),
        "truncated sparse matrix");
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(n));
  for (std::int64_t k = 0; k < n; ++k) {
    const auto i = getInt(), j = getInt();
    check(i >= 0 && i < rows && j >= 0 && j < cols, "a sparse entry out of range");
    t.emplace_back(int(i), int(j), get());
  }
  Eigen::SparseMatrix<double> m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

void StateReader::finish() const {
  check(position_ == bytes_.size(), std::to_string(bytes_.size() - position_) +
                                        " bytes after the state (another build's format?)");
}

}  // namespace flexdie
