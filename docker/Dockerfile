# cohelm on Debian 12: the same package list and build as ./cohelm build.
FROM debian:12
WORKDIR /opt/cohelm
COPY deploy/debian-packages.txt deploy/debian-packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(sed -e 's/#.*//' deploy/debian-packages.txt) \
 && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
 && cmake --build build --parallel
ENV COHELM_SOURCE_DIR=/opt/cohelm
