function vehicle = vds_load_vehicle(path)
%VDS_LOAD_VEHICLE  A vehicle file (JSON, docs/vehicle-file.md) as a struct.
%   v = vds_load_vehicle('data/example-6x6.json'). The file is read by the library's strict
%   reader (every key known, every number in its range); errors have the identifier
%   vds:io_error or vds:invalid_input and name the file, the field, the value and what is allowed.
  vehicle = vds_vehicle_mex('file', path);
end
