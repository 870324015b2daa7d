# xanim on Debian 12 slim: the package and what it depends on, nothing else (README "Install").
# Make the package first, then build the image from the checkout:
#   scripts/package.sh build                   # build/package/xanim_<version>_amd64.deb
#   docker build -t xanim .                    # --build-arg BUILD=build-test for another folder
#   docker run --rm -v "$PWD:/work" xanim render spaceport --size 320x180 --out out/s.####.exr
# The one RUN line is scripts/install-package.sh, which the package test (tests/package) runs
# verbatim into a chroot-like root: the image is made by the tested steps.
FROM debian:12-slim
ARG BUILD=build
COPY ${BUILD}/package/xanim_*_amd64.deb scripts/install-package.sh /tmp/xanim/
RUN /tmp/xanim/install-package.sh /tmp/xanim/xanim_*_amd64.deb && rm -rf /tmp/xanim
WORKDIR /work
ENTRYPOINT ["xanim"]
