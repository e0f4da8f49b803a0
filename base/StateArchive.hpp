// A process's state as a binary stream, for checkpoint and restart (docs/protocol.md,
// "Checkpoint and restart"): a header (magic "FLXS", format version, kind), then values written
// exactly -- doubles as their raw IEEE 754 bytes, integers as 64 bits, both in the host's byte
// order -- so that a state read back is bitwise the one written. The reader throws UserError
// naming the source when the stream ends early or its header is not the expected kind.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace flexdie {

class StateWriter {
 public:
  // `kind`: what the state is of, e.g. "sheet", "die", "coupler".
  explicit StateWriter(const std::string& kind);

  void put(double value) { raw(&value, sizeof value); }
  void putInt(std::int64_t value) { raw(&value, sizeof value); }
  void putBool(bool value) { putInt(value ? 1 : 0); }
  void put(const std::string& text);
  void put(const std::vector<double>& values);
  void put(const std::map<std::string, double>& values);
  template <class Derived>
  void put(const Eigen::DenseBase<Derived>& m) {
    putInt(m.rows());
    putInt(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) put(double(m(i, j)));
  }
  void put(const Eigen::SparseMatrix<double>& m);

  const std::string& bytes() const { return bytes_; }

 private:
  void raw(const void* data, std::size_t size);
  std::string bytes_;
};

class StateReader {
 public:
  // `source` names the stream in errors (a file path).
  StateReader(std::string bytes, const std::string& kind, std::string source);

  double get();
  std::int64_t getInt();
  bool getBool() { return getInt() != 0; }
  std::string getString();
  std::vector<double> getDoubles();
  std::map<std::string, double> getMap();
  Eigen::MatrixXd getMatrix();
  Eigen::VectorXd getVector();
  Eigen::SparseMatrix<double> getSparse();
  // A fixed-size Eigen matrix (Vector2d, Matrix3d, ...), checked against its size.
  template <class Fixed>
  Fixed getFixed() {
    const Eigen::MatrixXd m = getMatrix();
    check(m.rows() == Fixed::RowsAtCompileTime && m.cols() == Fixed::ColsAtCompileTime,
          "a matrix of another size");
    return m;
  }
  // UserError unless every byte was read.
  void finish() const;
  // UserError "<source>: <what>" (a state that does not fit this build's model).
  void check(bool condition, const std::string& what) const;

 private:
  void raw(void* data, std::size_t size);
  std::string bytes_;
  std::size_t position_ = 0;
  std::string source_;
};

}  // namespace flexdie
