// SPDX-License-Identifier: GPL-3.0-or-later
#include "h5/file.hpp"

#include "core/error.hpp"
#include "core/output_file.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace tomodem::h5 {

namespace {

void silence_hdf5_error_stack() {
    // Our exceptions carry the message; HDF5's own stack dump on stderr would only confuse.
    static const bool done = [] {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        return true;
    }();
    (void)done;
}

std::string parent_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
}

} // namespace

Id& Id::operator=(Id&& o) noexcept {
    if (this != &o) {
        reset();
        id_ = o.id_;
        close_ = o.close_;
        o.id_ = H5I_INVALID_HID;
    }
    return *this;
}

void Id::reset() {
    if (id_ >= 0 && close_)
        close_(id_);
    id_ = H5I_INVALID_HID;
}

template <> hid_t native_type<double>() {
    return H5T_NATIVE_DOUBLE;
}
template <> hid_t native_type<float>() {
    return H5T_NATIVE_FLOAT;
}
template <> hid_t native_type<std::int64_t>() {
    return H5T_NATIVE_INT64;
}
template <> hid_t native_type<std::int32_t>() {
    return H5T_NATIVE_INT32;
}
template <> hid_t native_type<std::uint32_t>() {
    return H5T_NATIVE_UINT32;
}
template <> hid_t native_type<std::uint8_t>() {
    return H5T_NATIVE_UINT8;
}
template <> hid_t native_type<std::int8_t>() {
    return H5T_NATIVE_INT8;
}

File File::create(const std::filesystem::path& path) {
    silence_hdf5_error_stack();
    Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    // The core driver without a backing store: the file grows in memory, 1 MiB at a time.
    if (!fapl.valid() || H5Pset_fapl_core(fapl.get(), 1 << 20, 0) < 0)
        throw std::runtime_error("cannot set up HDF5 file '" + path.string() + "'");
    Id id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
    if (!id.valid())
        throw std::runtime_error("cannot create HDF5 file '" + path.string() + "'");
    return File(std::move(id), path.string(), true);
}

File::~File() {
    if (writing_ && file_.valid()) {
        try {
            close();
        } catch (const std::exception&) {
            // Only a writer that did not call close() gets here; it asked not to know.
        }
    }
}

File File::open_read(const std::filesystem::path& path) {
    silence_hdf5_error_stack();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError("'" + path.string() + "' does not exist or is not a file");
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw InputError("'" + path.string() + "' is not an HDF5 file");
    Id id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!id.valid())
        throw InputError("cannot open HDF5 file '" + path.string() + "'");
    return File(std::move(id), path.string(), false);
}

void File::close() {
    if (!writing_ || !file_.valid()) {
        file_.reset();
        return;
    }
    std::vector<char> image;
    if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) >= 0) {
        const ssize_t size = H5Fget_file_image(file_.get(), nullptr, 0);
        if (size > 0) {
            image.resize(static_cast<std::size_t>(size));
            if (H5Fget_file_image(file_.get(), image.data(), image.size()) != size)
                image.clear();
        }
    }
    file_.reset();
    if (image.empty())
        throw std::runtime_error("cannot write HDF5 file '" + path_ + "': no file image");
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(image.data(), static_cast<std::streamsize>(image.size()));
    finish_output(out, path_);
}

void File::fail(const std::string& what) const {
    throw InputError("'" + path_ + "': " + what);
}

bool File::exists(const std::string& object) const {
    if (object == "/")
        return true;
    // H5Lexists needs every parent to exist, so walk the path one component at a time.
    std::size_t pos = 0;
    while (pos != std::string::npos) {
        pos = object.find('/', pos + 1);
        const std::string prefix = object.substr(0, pos);
        if (prefix.empty() || prefix == "/")
            continue;
        if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0)
            return false;
    }
    return true;
}

void File::create_group(const std::string& group) {
    if (exists(group))
        return;
    Id plist(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(plist.get(), 1);
    Id g(H5Gcreate2(id(), group.c_str(), plist.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid())
        throw std::runtime_error("'" + path_ + "': cannot create group " + group);
}

Id File::open_object(const std::string& object) const {
    if (!exists(object))
        fail("missing object '" + object + "'");
    Id o(H5Oopen(id(), object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o.valid())
        fail("cannot open '" + object + "'");
    return o;
}

Id File::open_dataset(const std::string& dataset) const {
    if (!exists(dataset))
        fail("missing dataset '" + dataset + "'");
    Id d(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d.valid())
        fail("'" + dataset + "' is not a dataset");
    return d;
}

template <class T>
void File::write(const std::string& dataset, const std::vector<T>& data,
                 const std::vector<std::size_t>& dims, const std::string& unit, bool compress) {
    std::vector<hsize_t> hdims(dims.begin(), dims.end());
    std::size_t count = 1;
    for (auto d : dims)
        count *= d;
    if (count != data.size())
        throw std::logic_error("dataset " + dataset + ": shape does not match the data size");
    create_group(parent_of(dataset));
    Id space(H5Screate_simple(static_cast<int>(hdims.size()), hdims.data(), nullptr), H5Sclose);
    Id plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (compress && count > 4096) {
        std::vector<hsize_t> chunk = hdims;
        chunk[0] = std::min<hsize_t>(hdims[0], std::max<hsize_t>(1, 65536 / (count / hdims[0])));
        H5Pset_chunk(plist.get(), static_cast<int>(chunk.size()), chunk.data());
        H5Pset_shuffle(plist.get());
        H5Pset_deflate(plist.get(), 4);
    }
    Id d(H5Dcreate2(id(), dataset.c_str(), native_type<T>(), space.get(), H5P_DEFAULT, plist.get(),
                    H5P_DEFAULT),
         H5Dclose);
    // An empty dataset has nothing to write (and HDF5 refuses the null buffer of an empty vector).
    if (!d.valid() || (count > 0 && H5Dwrite(d.get(), native_type<T>(), H5S_ALL, H5S_ALL,
                                             H5P_DEFAULT, data.data()) < 0))
        throw std::runtime_error("'" + path_ + "': cannot write dataset " + dataset);
    if (!unit.empty())
        set_attribute(dataset, "unit", unit);
}

std::vector<std::size_t> File::shape(const std::string& dataset) const {
    Id d = open_dataset(dataset);
    Id space(H5Dget_space(d.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return {dims.begin(), dims.end()};
}

File::ElementType File::element_type(const std::string& dataset) const {
    Id d = open_dataset(dataset);
    Id type(H5Dget_type(d.get()), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type.get());
    const std::size_t bytes = H5Tget_size(type.get());
    if (cls == H5T_FLOAT)
        return {"float", bytes};
    if (cls == H5T_INTEGER)
        return {H5Tget_sign(type.get()) == H5T_SGN_NONE ? "uint" : "int", bytes};
    return {"other", bytes};
}

template <class T>
std::vector<T> File::read(const std::string& dataset, std::vector<std::size_t>* dims_out) const {
    Id d = open_dataset(dataset);
    Id type(H5Dget_type(d.get()), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type.get());
    if (cls != H5T_INTEGER && cls != H5T_FLOAT)
        fail("dataset '" + dataset + "' is not numeric");
    if (std::is_integral_v<T> && cls == H5T_FLOAT)
        fail("dataset '" + dataset + "' holds floating-point values where integers are expected");
    const auto dims = shape(dataset);
    std::size_t count = 1;
    for (auto n : dims)
        count *= n;
    std::vector<T> data(count);
    if (count > 0 &&
        H5Dread(d.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
        fail("cannot read dataset '" + dataset + "'");
    if (dims_out)
        *dims_out = dims;
    return data;
}

void File::create_series(const std::string& dataset, std::size_t columns, const std::string& unit) {
    create_group(parent_of(dataset));
    hsize_t dims[2] = {0, columns};
    hsize_t maxdims[2] = {H5S_UNLIMITED, columns};
    Id space(H5Screate_simple(2, dims, maxdims), H5Sclose);
    Id plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    hsize_t chunk[2] = {std::max<hsize_t>(1, 8192 / std::max<std::size_t>(columns, 1)), columns};
    H5Pset_chunk(plist.get(), 2, chunk);
    Id d(H5Dcreate2(id(), dataset.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, plist.get(),
                    H5P_DEFAULT),
         H5Dclose);
    if (!d.valid())
        throw std::runtime_error("'" + path_ + "': cannot create series " + dataset);
    if (!unit.empty())
        set_attribute(dataset, "unit", unit);
}

void File::append_rows(const std::string& dataset, const std::vector<double>& rows) {
    Id d = open_dataset(dataset);
    const auto dims = shape(dataset);
    if (dims.size() != 2 || dims[1] == 0 || rows.size() % dims[1] != 0)
        throw std::logic_error("series " + dataset + ": row size does not match its columns");
    const hsize_t added = rows.size() / dims[1];
    hsize_t new_dims[2] = {dims[0] + added, dims[1]};
    H5Dset_extent(d.get(), new_dims);
    Id file_space(H5Dget_space(d.get()), H5Sclose);
    hsize_t start[2] = {dims[0], 0};
    hsize_t count[2] = {added, dims[1]};
    H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    Id mem_space(H5Screate_simple(2, count, nullptr), H5Sclose);
    if (H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                 rows.data()) < 0)
        throw std::runtime_error("'" + path_ + "': cannot append to " + dataset);
}

void File::write_attribute(const std::string& object, const std::string& name, hid_t type,
                           const void* data, std::size_t count) {
    Id o = open_object(object);
    if (H5Aexists(o.get(), name.c_str()) > 0)
        H5Adelete(o.get(), name.c_str());
    const hsize_t n = count;
    Id space(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
    Id a(H5Acreate2(o.get(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid() || H5Awrite(a.get(), type, data) < 0)
        throw std::runtime_error("'" + path_ + "': cannot write attribute " + object + "@" + name);
}

void File::set_attribute(const std::string& object, const std::string& name,
                         const std::string& value) {
    Id type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    const char* p = value.c_str();
    write_attribute(object, name, type.get(), &p, 1);
}

void File::set_attribute(const std::string& object, const std::string& name, double value) {
    write_attribute(object, name, H5T_NATIVE_DOUBLE, &value, 1);
}

void File::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
    write_attribute(object, name, H5T_NATIVE_INT64, &value, 1);
}

void File::set_attribute(const std::string& object, const std::string& name,
                         const std::vector<double>& value) {
    write_attribute(object, name, H5T_NATIVE_DOUBLE, value.data(), value.size());
}

bool File::has_attribute(const std::string& object, const std::string& name) const {
    if (!exists(object))
        return false;
    Id o = open_object(object);
    return H5Aexists(o.get(), name.c_str()) > 0;
}

std::string File::string_attribute(const std::string& object, const std::string& name) const {
    if (!has_attribute(object, name))
        fail("missing attribute '" + name + "' on '" + object + "'");
    Id o = open_object(object);
    Id a(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    Id type(H5Aget_type(a.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING)
        fail("attribute '" + name + "' on '" + object + "' is not a string");
    if (H5Tis_variable_str(type.get()) > 0) {
        // Read with the file's own type: HDF5 will not convert between ASCII and UTF-8.
        Id mem(H5Tcopy(type.get()), H5Tclose);
        char* p = nullptr;
        if (H5Aread(a.get(), mem.get(), &p) < 0 || !p)
            fail("cannot read attribute '" + name + "'");
        std::string s(p);
        Id space(H5Aget_space(a.get()), H5Sclose);
        H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, &p);
        return s;
    }
    const std::size_t size = H5Tget_size(type.get());
    std::string s(size, '\0');
    if (H5Aread(a.get(), type.get(), s.data()) < 0)
        fail("cannot read attribute '" + name + "'");
    s.resize(std::strlen(s.c_str()));
    return s;
}

std::vector<double> File::double_array_attribute(const std::string& object,
                                                 const std::string& name) const {
    if (!has_attribute(object, name))
        fail("missing attribute '" + name + "' on '" + object + "'");
    Id o = open_object(object);
    Id a(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    Id type(H5Aget_type(a.get()), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type.get());
    if (cls != H5T_FLOAT && cls != H5T_INTEGER)
        fail("attribute '" + name + "' on '" + object + "' is not numeric");
    Id space(H5Aget_space(a.get()), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    std::vector<double> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
    if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()) < 0)
        fail("cannot read attribute '" + name + "'");
    return v;
}

double File::double_attribute(const std::string& object, const std::string& name) const {
    const auto v = double_array_attribute(object, name);
    if (v.size() != 1)
        fail("attribute '" + name + "' on '" + object + "' is not a scalar");
    return v[0];
}

#define TOMODEM_H5_INSTANTIATE(T)                                                                  \
    template void File::write<T>(const std::string&, const std::vector<T>&,                        \
                                 const std::vector<std::size_t>&, const std::string&, bool);       \
    template std::vector<T> File::read<T>(const std::string&, std::vector<std::size_t>*) const;
TOMODEM_H5_INSTANTIATE(double)
TOMODEM_H5_INSTANTIATE(float)
TOMODEM_H5_INSTANTIATE(std::int64_t)
TOMODEM_H5_INSTANTIATE(std::int32_t)
TOMODEM_H5_INSTANTIATE(std::uint32_t)
TOMODEM_H5_INSTANTIATE(std::uint8_t)
TOMODEM_H5_INSTANTIATE(std::int8_t)
#undef TOMODEM_H5_INSTANTIATE

} // namespace tomodem::h5
