# mrmpd, the DDS planning service, is built by the service issue (see server/README.md).
