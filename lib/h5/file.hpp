// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A thin RAII layer over the HDF5 C API: one File object per open file, objects named by
// absolute path ("/spheres/radius"), every error an exception that names the file and object.
#include <cstdint>
#include <filesystem>
#include <hdf5.h>
#include <string>
#include <vector>

namespace tomodem::h5 {

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Id {
public:
    Id() = default;
    Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    ~Id() { reset(); }
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
    Id& operator=(Id&& o) noexcept;
    hid_t get() const { return id_; }
    bool valid() const { return id_ >= 0; }
    void reset();

private:
    hid_t id_ = H5I_INVALID_HID;
    herr_t (*close_)(hid_t) = nullptr;
};

/// Element types a dataset may be written as or read into.
template <class T> hid_t native_type();

class File {
public:
    /// Creates a file for writing. It is built in memory and written to `path` (truncating it)
    /// by close(), with every write checked: HDF5 itself never meets a full disk, after which
    /// it would crash at exit.
    static File create(const std::filesystem::path& path);
    /// A file being written that was not closed is written now, errors ignored (a writer that
    /// must know calls close()).
    ~File();
    File(File&&) noexcept = default;
    File& operator=(File&&) noexcept = default;
    /// Opens an existing file read-only; throws InputError if absent or not HDF5.
    static File open_read(const std::filesystem::path& path);

    const std::string& path() const { return path_; }
    /// Closes the file; one being written is written to disk first, and any failure (a full
    /// disk, a file-size limit) throws. A writer calls this last: the destructor cannot report.
    void close();
    hid_t id() const { return file_.get(); }

    bool exists(const std::string& object) const;
    /// Creates a group and any missing parents.
    void create_group(const std::string& group);

    /// Writes a dataset of the given shape (row-major); `unit` becomes its "unit" attribute.
    /// Large datasets are chunked and deflated when `compress` is set.
    template <class T>
    void write(const std::string& dataset, const std::vector<T>& data,
               const std::vector<std::size_t>& dims, const std::string& unit = "",
               bool compress = false);
    /// 1-D convenience. The unit is a C string so that a braced shape such as {n, 3} can only
    /// select the overload above.
    template <class T>
    void write(const std::string& dataset, const std::vector<T>& data, const char* unit = "",
               bool compress = false) {
        write(dataset, data, {data.size()}, std::string(unit), compress);
    }

    /// The shape of a dataset; throws InputError naming it if it is missing.
    std::vector<std::size_t> shape(const std::string& dataset) const;
    /// How a dataset's numbers are stored: "float", "int" or "uint" and their size in bytes;
    /// "other" for anything else.
    struct ElementType {
        std::string kind;
        std::size_t bytes = 0;
    };
    ElementType element_type(const std::string& dataset) const;
    /// Reads a whole dataset, converting numerically to T; an integer T refuses floating data.
    template <class T>
    std::vector<T> read(const std::string& dataset, std::vector<std::size_t>* dims = nullptr) const;

    /// An extendible 2-D dataset [rows][columns] grown by append_rows (time series).
    void create_series(const std::string& dataset, std::size_t columns, const std::string& unit);
    void append_rows(const std::string& dataset, const std::vector<double>& rows);

    void set_attribute(const std::string& object, const std::string& name,
                       const std::string& value);
    void set_attribute(const std::string& object, const std::string& name, double value);
    void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
    void set_attribute(const std::string& object, const std::string& name,
                       const std::vector<double>& value);
    bool has_attribute(const std::string& object, const std::string& name) const;
    std::string string_attribute(const std::string& object, const std::string& name) const;
    double double_attribute(const std::string& object, const std::string& name) const;
    std::vector<double> double_array_attribute(const std::string& object,
                                               const std::string& name) const;

private:
    File(Id id, std::string path, bool writing)
        : file_(std::move(id)), path_(std::move(path)), writing_(writing) {}
    Id open_object(const std::string& object) const;
    Id open_dataset(const std::string& dataset) const;
    void write_attribute(const std::string& object, const std::string& name, hid_t type,
                         const void* data, std::size_t count);
    [[noreturn]] void fail(const std::string& what) const;

    Id file_;
    std::string path_;
    bool writing_ = false;
};

} // namespace tomodem::h5
