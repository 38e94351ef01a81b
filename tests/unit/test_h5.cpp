// HDF5 wrapper: write, read back, compare; atomic commit; errors that name file and object.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/io/h5.hpp"

namespace densus {
namespace {

namespace fs = std::filesystem;

/// A fresh directory per test, removed afterwards.
class H5Test : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("densus_h5_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

/// Runs `f`, expects a std::runtime_error, and returns its message.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error thrown";
  return {};
}

TEST_F(H5Test, RoundTripOfEveryType) {
  const std::string path = file("all.h5");
  const std::vector<double> profile = {0.0, -1.5, 1e-300, 3.25e12,
                                       std::numeric_limits<double>::infinity()};
  const std::vector<double> table = {1, 2, 3, 4, 5, 6};  // 2 rows x 3 columns
  const std::vector<std::int64_t> steps = {0, -7, std::numeric_limits<std::int64_t>::max()};
  {
    H5Writer w(path);
    w.attr("", "pi", 3.141592653589793);
    w.attr("", "seed", std::int64_t{-42});
    w.attr("", "n_grains", 1000);             // int
    w.attr("", "n_steps", std::size_t{123});  // size_t
    w.attr("", "git", std::string("v0.1-3-gabc-dirty"));
    w.attr("", "kind", "couette");  // a literal is a string, not a bool or a number
    w.attr("", "empty", std::string());
    w.attr("", "unicode", std::string("φ(K) = φc − b√K"));
    w.attr("", "campaign_text", std::string(100000, 'x'));  // beyond the 64 kB compact limit
    w.attr("", "coefficients", std::vector<double>{0.1, 0.2, 0.3});
    w.attr("", "long_vector", std::vector<double>(20000, 2.5));  // 160 kB
    w.attr("", "no_values", std::vector<double>());
    w.dataset("profile", profile);
    w.dataset("table", table, 2, 3);
    w.dataset("steps", steps);
    w.dataset("nothing", std::vector<double>{});
    w.commit();
  }
  const H5Reader r(path);
  EXPECT_EQ(r.attr_double("/", "pi"), 3.141592653589793);
  EXPECT_EQ(r.attr_int64("", "seed"), -42);
  EXPECT_EQ(r.attr_int64("", "n_grains"), 1000);
  EXPECT_EQ(r.attr_double("", "n_grains"), 1000.0);  // an integer reads as a double too
  EXPECT_EQ(r.attr_int64("", "n_steps"), 123);
  EXPECT_EQ(r.attr_string("", "git"), "v0.1-3-gabc-dirty");
  EXPECT_EQ(r.attr_string("", "kind"), "couette");
  EXPECT_EQ(r.attr_string("", "empty"), "");
  EXPECT_EQ(r.attr_string("", "unicode"), "φ(K) = φc − b√K");
  EXPECT_EQ(r.attr_string("", "campaign_text"), std::string(100000, 'x'));
  EXPECT_EQ(r.attr_doubles("", "coefficients"), (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(r.attr_doubles("", "long_vector"), std::vector<double>(20000, 2.5));
  EXPECT_TRUE(r.attr_doubles("", "no_values").empty());
  EXPECT_EQ(r.dataset_doubles("profile"), profile);
  EXPECT_EQ(r.dataset_int64s("steps"), steps);
  EXPECT_TRUE(r.dataset_doubles("nothing").empty());
  const H5Matrix m = r.dataset_matrix("/table");
  ASSERT_EQ(m.rows, 2u);
  ASSERT_EQ(m.cols, 3u);
  EXPECT_EQ(m.values, table);
  EXPECT_EQ(m(1, 0), 4.0);
}

TEST_F(H5Test, NaNSurvives) {
  const std::string path = file("nan.h5");
  {
    H5Writer w(path);
    w.attr("", "x", std::numeric_limits<double>::quiet_NaN());
    w.commit();
  }
  EXPECT_TRUE(std::isnan(H5Reader(path).attr_double("", "x")));
}

TEST_F(H5Test, NestedGroupsAreCreatedOnDemand) {
  const std::string path = file("nested.h5");
  {
    H5Writer w(path);
    w.attr("summary/mu", "mean", 0.38);
    w.attr("summary/mu", "stderr", 0.004);
    w.attr("/summary/mu/", "n_blocks", 32);  // slashes at either end are ignored
    w.attr("summary/phi", "mean", 0.80);
    w.dataset("profiles/velocity/y", std::vector<double>{0.5, 1.5});
    w.attr("profiles/velocity/y", "unit", std::string("d"));  // attribute on a dataset
    w.attr("summary/mu", "mean", 0.39);                       // replaced, not duplicated
    w.commit();
  }
  const H5Reader r(path);
  EXPECT_TRUE(r.exists("summary"));
  EXPECT_TRUE(r.exists("/summary/mu"));
  EXPECT_TRUE(r.exists("profiles/velocity/y"));
  EXPECT_TRUE(r.exists("/"));
  EXPECT_FALSE(r.exists("summary/tau"));
  EXPECT_FALSE(r.exists("no/such/deep/path"));
  EXPECT_FALSE(r.exists("profiles/velocity/y/below_a_dataset"));
  EXPECT_EQ(r.children("/"), (std::vector<std::string>{"profiles", "summary"}));
  EXPECT_EQ(r.children("summary"), (std::vector<std::string>{"mu", "phi"}));
  EXPECT_EQ(r.attr_names("summary/mu"), (std::vector<std::string>{"mean", "n_blocks", "stderr"}));
  EXPECT_TRUE(r.attr_names("/").empty());
  EXPECT_EQ(r.attr_double("summary/mu", "mean"), 0.39);
  EXPECT_EQ(r.attr_int64("summary/mu", "n_blocks"), 32);
  EXPECT_EQ(r.attr_string("profiles/velocity/y", "unit"), "d");
}

TEST_F(H5Test, NoFinalFileBeforeCommit) {
  const std::string path = file("run.h5");
  H5Writer w(path);
  w.attr("", "x", 1.0);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(path + ".tmp"));
  w.commit();
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_NE(error_of([&] { w.attr("", "y", 2.0); }).find("already committed"), std::string::npos);
}

TEST_F(H5Test, DestructorWithoutCommitLeavesNoFile) {
  const std::string path = file("killed.h5");
  {
    H5Writer w(path);
    w.dataset("x", std::vector<double>(1000, 1.0));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST_F(H5Test, CommitReplacesAnOlderFileAndAnAbortKeepsIt) {
  const std::string path = file("point.h5");
  for (double v : {1.0, 2.0}) {
    H5Writer w(path);
    w.attr("", "v", v);
    w.commit();
  }
  {
    H5Writer w(path);  // an aborted rerun must not damage the finished file
    w.attr("", "v", 3.0);
  }
  EXPECT_EQ(H5Reader(path).attr_double("", "v"), 2.0);
}

TEST_F(H5Test, ReadsFixedLengthStringsWrittenElsewhere) {
  // Other tools (h5py with numpy bytes, older codes) write fixed-length, NUL-padded strings.
  const std::string path = file("fixed.h5");
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, 8);
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, "name", type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char text[8] = {'c', 'o', 'u', 'e', 't', 't', 'e', '\0'};
  H5Awrite(a, type, text);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
  EXPECT_EQ(H5Reader(path).attr_string("", "name"), "couette");
}

TEST_F(H5Test, ErrorsNameTheFileAndTheObject) {
  const std::string path = file("errors.h5");
  {
    H5Writer w(path);
    w.attr("summary/mu", "mean", 0.38);
    w.attr("", "label", std::string("a"));
    w.dataset("timeseries/mu", std::vector<double>{1, 2, 3});
    EXPECT_NE(error_of([&] {
                w.dataset("timeseries/mu", std::vector<double>{1});
              }).find("'/timeseries/mu': already exists"),
              std::string::npos);
    EXPECT_NE(error_of([&] { w.dataset("grid", std::vector<double>(5), 2, 3); }).find("/grid"),
              std::string::npos);
    EXPECT_NE(error_of([&] { w.attr("", "big", std::uint64_t{1} << 63); }).find("'big'"),
              std::string::npos);
    w.commit();
  }
  const H5Reader r(path);
  ::testing::internal::CaptureStderr();  // HDF5 must not print its error stack

  const std::string no_attr = error_of([&] { r.attr_double("summary/mu", "stderr"); });
  EXPECT_NE(no_attr.find(path), std::string::npos) << no_attr;
  EXPECT_NE(no_attr.find("'stderr' of '/summary/mu'"), std::string::npos) << no_attr;

  const std::string no_group = error_of([&] { r.attr_double("summary/tau", "mean"); });
  EXPECT_NE(no_group.find("'/summary/tau': not found"), std::string::npos) << no_group;

  const std::string no_data = error_of([&] { r.dataset_doubles("profiles/phi"); });
  EXPECT_NE(no_data.find(path), std::string::npos) << no_data;
  EXPECT_NE(no_data.find("/profiles/phi"), std::string::npos) << no_data;

  EXPECT_NE(error_of([&] { r.dataset_matrix("timeseries/mu"); }).find("rank 1"), std::string::npos);
  EXPECT_NE(error_of([&] { r.dataset_doubles("summary"); }).find("not a dataset"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.dataset_int64s("timeseries/mu"); }).find("not an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.attr_int64("summary/mu", "mean"); }).find("not an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.attr_double("", "label"); }).find("not a number"), std::string::npos);
  EXPECT_NE(error_of([&] { r.children("timeseries/mu"); }).find("not a group"), std::string::npos);
  EXPECT_NE(error_of([&] { r.attr_names("nowhere"); }).find("'/nowhere'"), std::string::npos);

  const std::string missing = file("missing.h5");
  const std::string no_file = error_of([&] { H5Reader{missing}; });
  EXPECT_NE(no_file.find(missing), std::string::npos) << no_file;

  const std::string bad_dir = file("no/such/dir/out.h5");
  EXPECT_NE(error_of([&] { H5Writer{bad_dir}; }).find(bad_dir), std::string::npos);

  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(H5Test, NoHandleOutlivesItsWrapper) {
  const std::string path = file("handles.h5");
  {
    H5Writer w(path);
    w.attr("a/b", "x", 1.0);
    w.dataset("a/d", std::vector<double>{1, 2});
    error_of([&] { w.dataset("a/d", std::vector<double>{3}); });
    w.commit();
    const H5Reader r(path);
    r.attr_names("a/b");
    r.children("a");
    r.dataset_doubles("a/d");
    error_of([&] { r.attr_string("a/b", "x"); });
    error_of([&] { r.dataset_matrix("a/d"); });
  }
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL), 0);
}

}  // namespace
}  // namespace densus
